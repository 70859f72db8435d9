#pragma once
// What `kinframe-cli plot` and `report` are asked for: plain options, no Qt, so that the
// processing executable parses them (and shows them in --help) and hands the command to
// kinframe-cli-render, which draws it (README, "The command line").

#include <string>
#include <vector>

namespace kinframe::cli {

struct PanelRequest {
    std::string subject;
    std::string movement;
    int repetition = 1;
    std::string panel = "angles";  // angles, sync, statistics, agreement
    std::string axis = "xi";       // agreement: the axis shown
    std::vector<std::string> rows; // angles, agreement: the method rows (empty: "selected")
    std::string scope = "cohort";  // angles: cohort, subject or trial
    std::string joint;             // angles, statistics, agreement: empty = the analysed joint
    int width = 1200;
    int height = 400;
    std::string out; // .png or .svg
};

struct ReportRequest {
    std::string subject;  // empty: the cohort; else that subject's curves
    std::string movement; // empty: every movement; else only that movement's page
    std::string out;      // .pdf
};

} // namespace kinframe::cli
