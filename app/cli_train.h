#pragma once
// kinframe-cli train: its options and its run (cli_train.cpp).

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

struct TrainArgs {
    std::vector<std::string> sessions;
    std::string out;
    std::string cv; // "", "subject" or "movement"
    std::string learner = "xgboost";
    int rounds = 100;
    int depth = 3;
    double eta = 0.1;
    int smoothing = 21;
    std::string base = "PT";
    int jobs = 0;
    bool noCache = false;
};

/// Registers `train` on app; cmd gets the subcommand (parsed() after app.parse).
void addTrainCommand(CLI::App& app, TrainArgs& a, CLI::App*& cmd);
/// Runs it: 0 done, 1 bad input, 2 usage.
int runTrain(const TrainArgs& a);
