// Choosing the reader by content, and the QTM TSV writer (the simulator's MB output).

#include "kinframe/io/recording.h"
#include "kinframe/io/atomic_file.h"

#include <cstdio>
#include <fstream>

namespace kinframe::io {

std::string sniffFormat(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) {
        return "";
    }
    std::string head(4096, '\0');
    f.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<size_t>(f.gcount()));
    if (head.size() >= 512 && static_cast<unsigned char>(head[1]) == 0x50) {
        return "c3d";
    }
    std::string_view h = head;
    if (h.substr(0, 3) == "\xEF\xBB\xBF") {
        h.remove_prefix(3);
    }
    if (h.substr(0, 12) == "PathFileType") {
        return "trc";
    }
    if (h.find("# kinframe-kinect") != std::string_view::npos || h.substr(0, 7) == "time_s,") {
        return "kinframe-kinect";
    }
    const std::string_view keys[] = {"NO_OF_FRAMES", "NO_OF_MARKERS", "FILE_VERSION",
                                     "NO_OF_CAMERAS"};
    for (auto k : keys) {
        if (h.substr(0, k.size()) == k) {
            return "qtm-tsv";
        }
    }
    // Comma-separated rows of 101 fields starting with a tick count: KinectReader.
    const auto eol = h.find('\n');
    const std::string_view first = h.substr(0, eol);
    size_t commas = 0;
    for (char c : first) {
        commas += c == ',' ? 1 : 0;
    }
    if (commas >= 100 && !first.empty() && std::isdigit(static_cast<unsigned char>(first[0]))) {
        return "kinectreader-csv";
    }
    // A lone frame count, then a body count: NTU RGB+D.
    if (!first.empty() && first.find_first_not_of("0123456789\r") == std::string_view::npos) {
        return "ntu-skeleton";
    }
    return "";
}

Result<Recording> readRecording(const std::string& path) {
    std::string format = sniffFormat(path);
    if (format.empty()) {
        const auto dot = path.find_last_of('.');
        const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
        if (ext == "tsv") {
            format = "qtm-tsv";
        } else if (ext == "trc") {
            format = "trc";
        } else if (ext == "c3d") {
            format = "c3d";
        } else if (ext == "skeleton") {
            format = "ntu-skeleton";
        }
    }
    if (format == "qtm-tsv") {
        return readQtmTsv(path);
    }
    if (format == "trc") {
        return readTrc(path);
    }
    if (format == "c3d") {
        return readC3d(path);
    }
    if (format == "kinframe-kinect") {
        return readKinectCsv(path);
    }
    if (format == "ntu-skeleton") {
        return readNtuSkeleton(path);
    }
    if (format == "kinectreader-csv") {
        return readKinectReaderCsv(path);
    }
    std::ifstream probe(path);
    if (!probe) {
        return makeError("cannot open file", path);
    }
    Error e;
    e.file = path;
    e.line = 1;
    e.expected = "a QTM TSV, C3D, TRC, KinFrame Kinect CSV, NTU .skeleton or KinectReader CSV file";
    e.found = "content of none of these";
    return e;
}

Status writeQtmTsv(const Recording& r, const std::string& path) {
    const size_t m = r.labels.size();
    std::string out;
    out.reserve(r.frameCount() * (m * 27 + 20) + 1024);
    char buf[160];
    std::snprintf(
        buf, sizeof buf,
        "NO_OF_FRAMES\t%zu\r\nNO_OF_CAMERAS\t10\r\nNO_OF_MARKERS\t%zu\r\nFREQUENCY\t%g\r\n",
        r.frameCount(), m, r.rateHz);
    out += buf;
    out += "NO_OF_ANALOG\t0\r\nANALOG_FREQUENCY\t0\r\nDESCRIPTION\t--\r\nTIME_STAMP\t2026-01-01, "
           "00:00:00.000\t0.0\r\n";
    out += "DATA_INCLUDED\t3D\r\nMARKER_NAMES";
    for (const auto& l : r.labels) {
        out += "\t" + l;
    }
    out += "\r\nTRAJECTORY_TYPES";
    for (size_t j = 0; j < m; ++j) {
        out += "\tMeasured";
    }
    out += "\r\nFrame\tTime";
    for (const auto& l : r.labels) {
        out += "\t" + l + " X\t" + l + " Y\t" + l + " Z";
    }
    out += "\r\n";
    for (size_t k = 0; k < r.frameCount(); ++k) {
        std::snprintf(buf, sizeof buf, "%zu\t%.5f", k + 1, r.times[k]);
        out += buf;
        for (size_t j = 0; j < m; ++j) {
            const Vec3& p = r.at(k, j);
            if (r.isMissing(k, j) || !p.allFinite()) {
                out += "\t0.000\t0.000\t0.000"; // QTM maps gaps to zero
            } else {
                std::snprintf(buf, sizeof buf, "\t%.3f\t%.3f\t%.3f", p.x() * 1e3, p.y() * 1e3,
                              p.z() * 1e3);
                out += buf;
            }
        }
        out += "\r\n";
    }
    return writeFileAtomically(path, out);
}

} // namespace kinframe::io
