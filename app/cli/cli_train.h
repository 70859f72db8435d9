#pragma once
// kinframe-cli train: its arguments and its run (cli_train.cpp; registered by
// kinframe::cli::addTrainCommand, cli_common.h).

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
    bool quiet = false; // no progress lines on stderr
};

/// Runs it: 0 done, 1 bad input, 2 usage.
int runTrain(const TrainArgs& a);
