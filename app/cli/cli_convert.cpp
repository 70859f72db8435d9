// kinframe-cli convert FILE --to FORMAT --out FILE: any recording KinFrame reads, written in one
// of its formats.

#include "cli_common.h"

#include "kinframe/io/motion.h"
#include "kinframe/io/readers.h"
#include "kinframe/io/recording.h"
#include "kinframe/io/session.h"
#include "kinframe/io/session_init.h"
#include "kinframe/io/text.h"
#include "kinframe/model/body_model.h"
#include "kinframe/pipeline/analysis.h"
#include "kinframe/pipeline/exports.h"
#include "kinframe/util/files.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

namespace kinframe::cli {

namespace {

// `convert`: any recording KinFrame reads, written in one of its formats.
int runConvert(const std::string& file, const std::string& to, const std::string& out) {
    namespace io = kinframe::io;
    auto rec = io::readRecording(file);
    if (!rec) {
        std::cerr << "kinframe-cli convert: " << rec.error().str() << '\n';
        return 1;
    }
    const bool kinectLike = rec->labels == io::getKinectJointNames();
    if (to == "kinect-csv" && !kinectLike) {
        std::cerr << "kinframe-cli convert: " << file << " is a " << rec->format << " recording of "
                  << rec->labelCount()
                  << " markers or bodies, not the 25 Kinect SDK joints: --to kinect-csv needs a "
                     "Kinect-like skeleton (use trc, c3d or qtm-tsv)\n";
        return 2;
    }
    if (rec->hasBodies() || rec->samples.empty()) {
        std::cerr << "kinframe-cli convert: " << file
                  << " holds 6-DoF bodies, not points: no point format can carry them\n";
        return 1;
    }
    kinframe::Status st = kinframe::Ok{};
    if (to == "kinect-csv") {
        st = io::writeKinectCsv(*rec, out);
    } else if (to == "trc") {
        st = io::writeTrc(*rec, out);
    } else if (to == "c3d") {
        st = io::writeC3d(*rec, out);
    } else {
        st = io::writeQtmTsv(*rec, out);
    }
    if (!st) {
        std::cerr << "kinframe-cli convert: " << st.error().str() << '\n';
        return 1;
    }
    std::cout << "wrote " << out << ": " << rec->frameCount() << " frames of " << rec->labelCount()
              << (kinectLike ? " Kinect joints" : " points") << " (" << rec->format << " → " << to
              << ")\n";
    return 0;
}

} // namespace

void addConvertCommand(CLI::App& app, Commands& commands) {
    struct Args {
        std::string convertFile;
        std::string convertTo;
        std::string convertOut;
    };
    auto a = std::make_shared<Args>();
    auto& [convertFile, convertTo, convertOut] = *a;
    auto* convert = app.add_subcommand(
        "convert", "Write any recording KinFrame reads in one of its formats (Kinect CSV, TRC, "
                   "C3D, QTM TSV)");
    convert->add_option("FILE", convertFile, "A recording (read by content, as info does)")
        ->required()
        ->check(CLI::ExistingFile);
    convert->add_option("--to", convertTo, "kinect-csv, trc, c3d or qtm-tsv")
        ->required()
        ->check(CLI::IsMember({"kinect-csv", "trc", "c3d", "qtm-tsv"}));
    convert->add_option("--out", convertOut, "The file to write")->required();
    commands.push_back({convert, [a] {
                            auto& [convertFile, convertTo, convertOut] = *a;
                            return runConvert(convertFile, convertTo, convertOut);
                        }});
}

} // namespace kinframe::cli
