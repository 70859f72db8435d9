#pragma once
// What kinframe-cli's subcommands share: how each registers (its options are parsed in its own
// file, cli_<command>.cpp) and runs, the session loader, progress, and the checks of sizes and
// file names.

#include "kinframe/io/session.h"
#include "kinframe/pipeline/session_data.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace kinframe::cli {

/// A registered subcommand and what runs it once the command line is parsed (its exit code:
/// 0 done, 1 bad input, 2 usage).
struct Command {
    CLI::App* app = nullptr;
    std::function<int()> run;
};
using Commands = std::vector<Command>;

/// The program's own command line (the render helper and Qt take it whole).
struct Context {
    int argc = 0;
    char** argv = nullptr;
};

/// Each subcommand's registration (cli_<command>.cpp), in the order `--help` lists them.
void addInfoCommand(CLI::App& app, Commands& commands);
void addProcessCommand(CLI::App& app, Commands& commands);
void addTrainCommand(CLI::App& app, Commands& commands);
void addMergeCommand(CLI::App& app, Commands& commands);
void addEventsCommand(CLI::App& app, Commands& commands);
void addInitCommand(CLI::App& app, Commands& commands);
void addConvertCommand(CLI::App& app, Commands& commands);
void addExportCommand(CLI::App& app, Commands& commands);
void addImportCommand(CLI::App& app, Commands& commands);
void addSimulateCommand(CLI::App& app, Commands& commands);
/// The drawing commands: registered where they can be drawn (kinframe-cli-render) or handed to
/// the helper that draws them (kinframe-cli).
void addPlotCommand(CLI::App& app, Commands& commands, const Context& ctx);
void addReportCommand(CLI::App& app, Commands& commands, const Context& ctx);
void addVideoCommand(CLI::App& app, Commands& commands, const Context& ctx);
void addSnapshotCommand(CLI::App& app, Commands& commands, const Context& ctx);

/// "1280x720" → width, height; false when malformed.
bool parseSize(const std::string& s, int& w, int& h);
/// A session and its edits, or nullopt after printing what is wrong ("kinframe-cli COMMAND: …").
std::optional<std::pair<io::Session, io::Edits>> loadSessionAndEdits(const std::string& folder,
                                                                     const std::string& command);
/// Progress on a terminal as a bar, otherwise as plain lines; none when quiet.
pipeline::ProgressFn makeProgress(bool quiet);
/// The process's peak resident memory (MB).
double peakRssMb();
double secondsSince(std::chrono::steady_clock::time_point t);
/// For a picture's or a document's --out: the name must say what the file will hold, in any
/// case ("expected a .png or .svg file name, found …").
CLI::Validator makeExtensionCheck(std::vector<std::string> extensions);
#ifdef KINFRAME_RENDER_HELPER
/// Hands the command line whole to kinframe-cli-render beside this executable; returns only
/// when it cannot be started.
int runRenderHelper(char** argv);
#endif

} // namespace kinframe::cli
