// kinframe-cli: batch processing and offscreen pictures, without a window. Each subcommand
// registers its options and its run in its own file (cli_<command>.cpp); this file parses the
// command line and runs the one given.

#include "cli_common.h"

#include "kinframe/util/allocator.h"
#include "kinframe/version.h"

#include "allocator.h"

#include <CLI/CLI.hpp>

#include <iostream>
#include <new>
#include <string>

namespace {

int runCli(int argc, char** argv) {
    using namespace kinframe::cli;
    CLI::App app{"kinframe-cli: Kinect segment frames against a marker-based reference, "
                 "batch processing and offscreen pictures."};
    app.set_version_flag("--version", std::string("kinframe-cli ") + kinframe::kVersion +
                                          "\nallocator: " + kinframe::app::describeAllocator());
    app.require_subcommand(1);
    const Context ctx{argc, argv};
    Commands commands;
    addInfoCommand(app, commands);
    addProcessCommand(app, commands);
    addTrainCommand(app, commands);
    addMergeCommand(app, commands);
    addEventsCommand(app, commands);
    addInitCommand(app, commands);
    addConvertCommand(app, commands);
    addExportCommand(app, commands);
    addImportCommand(app, commands);
    addSimulateCommand(app, commands);
    addPlotCommand(app, commands, ctx);
    addReportCommand(app, commands, ctx);
    addVideoCommand(app, commands, ctx);
    addSnapshotCommand(app, commands, ctx);

    // A first word that is neither an option nor a command: say which, and the commands.
    if (argc > 1 && argv[1][0] != '-') {
        std::string names;
        bool known = false;
        for (const CLI::App* sub : app.get_subcommands({})) {
            known = known || sub->get_name() == argv[1];
            names += (names.empty() ? "" : ", ") + sub->get_name();
        }
        if (!known) {
            std::cerr << "kinframe-cli: unknown command \"" << argv[1]
                      << "\" (the commands: " << names << "; kinframe-cli --help)\n";
            return 2;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    for (const Command& c : commands) {
        if (c.app->parsed()) {
            return c.run();
        }
    }
    return 0;
}

} // namespace

// No exception ever escapes: an unexpected one ends with a message and exit 1, never a signal.
int main(int argc, char** argv) {
    kinframe::tuneAllocator();
    try {
        return runCli(argc, argv);
    } catch (const std::bad_alloc&) {
        std::cerr << "kinframe-cli: out of memory\n";
    } catch (const std::exception& e) {
        std::cerr << "kinframe-cli: unexpected error: " << e.what() << '\n';
    } catch (...) {
        std::cerr << "kinframe-cli: unexpected error\n";
    }
    return 1;
}
