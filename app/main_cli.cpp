// kinframe-cli: batch processing and offscreen pictures, without a window.

#include "kinframe/version.h"

#ifdef KINFRAME_WITH_SCENE
#include "kinframe/scene/scene.h"
#endif

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <string>

namespace {

// "1280x720" → width, height; false when malformed.
bool parseSize(const std::string& s, int& w, int& h) {
    const auto x = s.find('x');
    if (x == std::string::npos) {
        return false;
    }
    try {
        size_t used = 0;
        w = std::stoi(s.substr(0, x), &used);
        if (used != x) {
            return false;
        }
        const std::string hs = s.substr(x + 1);
        h = std::stoi(hs, &used);
        return used == hs.size();
    } catch (const std::exception&) {
        return false;
    }
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"kinframe-cli: Kinect segment frames against a marker-based reference, "
                 "batch processing and offscreen pictures."};
    app.set_version_flag("--version", std::string("kinframe-cli ") + kinframe::kVersion);
    app.require_subcommand(1);

#ifdef KINFRAME_WITH_SCENE
    auto* snap = app.add_subcommand("snapshot", "Render a picture of the 3D view offscreen (PNG)");
    bool demoScene = false;
    std::string out;
    std::string size = "800x600";
    std::string camera = "oblique";
    snap->add_flag("--demo-scene", demoScene, "Render the fixed demo scene (grid, axes, figure)");
    snap->add_option("--out", out, "Output PNG file")->required();
    snap->add_option("--size", size, "Image size WxH")->capture_default_str();
    snap->add_option("--camera", camera, "Camera preset: front, side, top, oblique")
        ->capture_default_str()
        ->check(CLI::IsMember({"front", "side", "top", "oblique"}));
#endif

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }

#ifdef KINFRAME_WITH_SCENE
    if (snap->parsed()) {
        int w = 0;
        int h = 0;
        if (!parseSize(size, w, h)) {
            std::cerr << "kinframe-cli snapshot: --size expects WxH, found " << size << '\n';
            return 2;
        }
        if (!demoScene) {
            std::cerr << "kinframe-cli snapshot: give --demo-scene (session snapshots need a "
                         "session reader, not built yet)\n";
            return 2;
        }
        using kinframe::scene::CameraPreset;
        const CameraPreset preset = camera == "front" ? CameraPreset::Front
                                    : camera == "side" ? CameraPreset::Side
                                    : camera == "top"  ? CameraPreset::Top
                                                       : CameraPreset::Oblique;
        const auto status =
            kinframe::scene::renderToPng(kinframe::scene::makeDemoScene(), preset, w, h, out);
        if (!status) {
            std::cerr << "kinframe-cli snapshot: " << status.error().str() << '\n';
            return 1;
        }
        return 0;
    }
#endif
    return 0;
}
