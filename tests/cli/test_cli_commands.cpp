// kinframe-cli's commands as a user types them, without a display (label cli; also run under
// the address and undefined-behaviour sanitizers in CI).

#include "cli_run.h"
#include "kinframe/io/motion.h"
#include "kinframe/io/recording.h"
#include "kinframe/io/session.h"
#include "kinframe/model/movements.h"
#include "kinframe/util/files.h"
#include "kinframe/version.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <tuple>

using kinframe::test::CliRun;
using kinframe::test::runCli;
using kinframe::test::runCommand;
namespace fs = std::filesystem;

namespace {
const std::string kTemp = KINFRAME_TEST_TEMP;

std::string tempDir(const std::string& name) {
    const std::string d = kTemp + "/cli_commands/" + name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}
} // namespace

TEST(Cli, VersionPrintsTheVersion) {
    const CliRun r = runCli("--version");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.output.find(kinframe::kVersion), std::string::npos) << r.output;
}

// The executables' allocator settings (app/allocator.cpp) are read by jemalloc only if its
// malloc_conf symbol is the executable's: this is what jemalloc itself reports.
TEST(Cli, VersionNamesTheAllocatorAndItsHugePages) {
    const CliRun r = runCli("--version");
    EXPECT_EQ(r.code, 0);
#ifdef KINFRAME_WITH_JEMALLOC
    EXPECT_NE(r.output.find("allocator: jemalloc "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("(transparent huge pages: always, purging in a background thread)"),
              std::string::npos)
        << r.output;
#elif defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    EXPECT_NE(r.output.find("allocator: the sanitizer's allocator"), std::string::npos) << r.output;
#else
    EXPECT_NE(r.output.find("allocator: glibc malloc"), std::string::npos) << r.output;
#endif
}

TEST(Cli, HelpListsTheSubcommands) {
    const CliRun r = runCli("--help");
    EXPECT_EQ(r.code, 0);
    for (const char* sub : {"info", "process", "simulate", "events"}) {
        EXPECT_NE(r.output.find(sub), std::string::npos) << sub << "\n" << r.output;
    }
}

TEST(Cli, TheProcessingExecutableLoadsNeitherQtNorVtk) {
    // Its start is part of every command's time: the libraries it needs, as the loader lists
    // them, are core's (TBB) and the system's, never the GUI's.
    const CliRun r = runCommand(std::string("ldd \"") + KINFRAME_CLI_EXE + "\"");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("libtbb"), std::string::npos) << r.output;
    for (const char* gui : {"libQt6", "libvtk", "libopencv"}) {
        EXPECT_EQ(r.output.find(gui), std::string::npos) << gui << "\n" << r.output;
    }
}

TEST(Cli, ADrawingCommandWithoutItsRendererSaysWhy) {
    // plot, report, video and snapshot run kinframe-cli-render beside kinframe-cli; alone, the
    // command fails with the path it looked for, and writes nothing.
    const fs::path cli(KINFRAME_CLI_EXE);
    if (!fs::exists(cli.parent_path() / "kinframe-cli-render")) {
        GTEST_SKIP() << "built without the GUI: no drawing commands";
    }
    const std::string dir = tempDir("alone");
    fs::copy_file(cli, fs::path(dir) / "kinframe-cli");
    const std::string png = dir + "/demo.png";
    const CliRun r =
        runCommand("\"" + dir + "/kinframe-cli\" snapshot --demo-scene --out \"" + png + "\"");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot start " + dir + "/kinframe-cli-render"), std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(png));
}

TEST(Cli, UnknownSubcommandIsAUsageError) {
    const CliRun r = runCli("frobnicate");
    EXPECT_EQ(r.code, 2) << r.output;
}

TEST(CliInfo, JsonKeepsALabelWrittenInWindows1252) {
    const std::string dir = tempDir("latin1");
    const std::string path = dir + "/latin1.tsv";
    ASSERT_TRUE(kinframe::util::writeFileAtomically(
                    path, "NO_OF_FRAMES\t2\nNO_OF_MARKERS\t1\nFREQUENCY\t100\n"
                          "MARKER_NAMES\t\xC9paule\nFrame\tTime\tX\tY\tZ\n"
                          "1\t0.00\t1\t2\t3\n2\t0.01\t1\t2\t3\n")
                    .ok());
    const CliRun r = runCli("info --json \"" + path + "\"");
    ASSERT_EQ(r.code, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["labels"][0]["name"], "\u00C9paule");
    EXPECT_EQ(j["frames"], 2);
}

TEST(CliInfo, EveryCraftedFileEndsWithExitOneAndItsNameNeverASignal) {
    // The kept hostile inputs of every reader, and truncated copies of the real recordings.
    std::vector<fs::path> files;
    for (const auto& d : fs::directory_iterator(KINFRAME_FUZZ_REGRESSIONS_DIR)) {
        for (const auto& f : fs::directory_iterator(d.path())) {
            files.push_back(f.path());
        }
    }
    const fs::path real = KINFRAME_REAL_SAMPLES_DIR;
    if (fs::exists(real)) {
        const std::string dir = tempDir("truncated");
        // The first eight files of each folder, in name order: every file of every format
        // folder, not the hundreds of one format a cohort's folders hold (UI-PRMD).
        std::vector<fs::path> realFiles;
        for (const auto& f : fs::recursive_directory_iterator(real)) {
            if (f.is_regular_file() && f.path().extension() != ".md") {
                realFiles.push_back(f.path());
            }
        }
        std::sort(realFiles.begin(), realFiles.end());
        std::map<fs::path, int> perFolder;
        for (const fs::path& f : realFiles) {
            if (++perFolder[f.parent_path()] > 8) {
                continue;
            }
            const auto bytes = kinframe::util::readWholeFile(f.string());
            ASSERT_TRUE(bytes.ok());
            for (size_t cut : {size_t{100}, size_t{700}, bytes->size() / 2}) {
                const fs::path out =
                    fs::path(dir) / (std::to_string(cut) + "_" + f.filename().string());
                ASSERT_TRUE(
                    kinframe::util::writeFileAtomically(out.string(), bytes->substr(0, cut)).ok());
                files.push_back(out);
            }
        }
    }
    ASSERT_GE(files.size(), 6u);
    for (const auto& f : files) {
        const CliRun r = runCli("info --json \"" + f.string() + "\"");
        ASSERT_EQ(r.signal, 0) << f << " ended by signal " << r.signal << "\n" << r.output;
        ASSERT_TRUE(r.code == 0 || r.code == 1) << f << ": exit " << r.code << "\n" << r.output;
        if (r.code == 1) {
            EXPECT_NE(r.output.find(f.filename().string()), std::string::npos)
                << f << ": the message does not name the file\n"
                << r.output;
        } else {
            EXPECT_TRUE(nlohmann::json::accept(r.output)) << f << "\n" << r.output;
        }
    }
}

namespace {

std::string firstLine(const std::string& path) {
    const auto text = kinframe::util::readWholeFile(path);
    if (!text) {
        return "";
    }
    return text->substr(0, text->find('\n'));
}

// Rows of stats.csv as "movement,joint,method,axis" → the rest of the row.
std::map<std::string, std::string> statsRows(const std::string& path) {
    std::map<std::string, std::string> rows;
    const auto text = kinframe::util::readWholeFile(path);
    size_t start = text->find('\n') + 1;
    while (start < text->size()) {
        const size_t end = text->find('\n', start);
        const std::string line = text->substr(start, end - start);
        size_t p = 0;
        for (int c = 0; c < 4; ++c) {
            p = line.find(',', p) + 1;
        }
        rows[line.substr(0, p - 1)] = line.substr(p);
        start = end + 1;
    }
    return rows;
}

const std::string kMini = std::string(KINFRAME_SAMPLE_SESSIONS_DIR) + "/mini";

} // namespace

TEST(CliProcess, WritesTheSixExportsWithTheirColumns) {
    const std::string out = tempDir("process_mini");
    const CliRun r = runCli("process \"" + kMini + "\" --out \"" + out + "\" --quiet");
    ASSERT_EQ(r.code, 0) << r.output;
    // FORMATS.md's columns, in order (stats.csv has n_na and outliers after them).
    EXPECT_EQ(firstLine(out + "/curves.csv"),
              "subject,movement,repetition,joint,system,method,axis,percent,angle_deg");
    EXPECT_EQ(firstLine(out + "/cohort.csv"),
              "movement,joint,system,method,axis,percent,mean_deg,sd_deg,n");
    EXPECT_EQ(firstLine(out + "/stats.csv")
                  .rfind("movement,joint,method,axis,r_mean,r_sd,rmse_mean,rmse_sd,n", 0),
              0u)
        << firstLine(out + "/stats.csv");
    EXPECT_EQ(firstLine(out + "/stats.csv"),
              "movement,joint,method,axis,r_mean,r_sd,rmse_mean,rmse_sd,n,n_na,outliers,geo_mean,"
              "geo_sd,jump_trials,impossible");
    EXPECT_EQ(firstLine(out + "/ranking.csv"),
              "segment,joint,movement,method,r_mean,rmse_mean,geo_mean,rank_r,rank_rmse,rank_geo,"
              "rank,score_deg,bootstrap_wins,recommended,note");
    EXPECT_EQ(firstLine(out + "/quality.csv").rfind("subject,movement,repetition", 0), 0u);
    const std::string qualityHead = firstLine(out + "/quality.csv");
    const std::string tail = ",unavailable_segments,angle_jumps,sync_r,twist_repairs,"
                             "registration_rms_mm,align_samples_skipped,pw_switches,"
                             "impossible_samples,notes";
    ASSERT_GT(qualityHead.size(), tail.size());
    EXPECT_EQ(qualityHead.substr(qualityHead.size() - tail.size()), tail);
    // Only what was computed: no zeros for segments no movement ranks (empty fields, no
    // recommendation), no statistics rows for joints no movement analyses.
    const auto ranking = kinframe::util::readWholeFile(out + "/ranking.csv");
    ASSERT_TRUE(ranking.ok());
    EXPECT_EQ(ranking->find("0.000000"), std::string::npos) << *ranking;
    // The head: no joint of it is analysed. The chest, the parent of the analysed shoulder and
    // elbow chain, is ranked like any segment (docs/METHODS.md §17).
    for (const char* kept : {"\nhead,,,"}) {
        const size_t at = ranking->find(kept);
        ASSERT_NE(at, std::string::npos) << kept;
        const std::string row = ranking->substr(at + 1, ranking->find('\n', at + 1) - at - 1);
        EXPECT_NE(row.find(",,,,,,,,,,,\"no movement analyses"), std::string::npos) << row;
    }
    EXPECT_NE(ranking->find("\nchest,,,TP,"), std::string::npos) << *ranking;
    const auto stats = kinframe::util::readWholeFile(out + "/stats.csv");
    ASSERT_TRUE(stats.ok());
    EXPECT_EQ(stats->find(",neck,"), std::string::npos);
    EXPECT_EQ(stats->find(",R_hip,"), std::string::npos) << "the mini session has no hip movement";
    const auto summary = kinframe::util::readWholeFile(out + "/summary.json");
    ASSERT_TRUE(summary.ok());
    const auto j = nlohmann::json::parse(*summary);
    EXPECT_TRUE(j.contains("kinframe_version"));
    EXPECT_TRUE(j.contains("settings"));
    // 6 trials of the mini session: 6 quality rows.
    const auto quality = kinframe::util::readWholeFile(out + "/quality.csv");
    EXPECT_EQ(std::count(quality->begin(), quality->end(), '\n'), 7);
}

// agreement.csv, spm.csv and spm_clusters.csv of a 5-subject session, recomputed from the same
// export's curves.csv and stats.csv by the golden scripts' numpy/scipy code.
TEST(CliProcess, AgreementAndSpmExportsMatchTheGoldenScripts) {
    const std::string dir = tempDir("agreement_spm");
    const std::string session = dir + "/session", out = dir + "/out";
    CliRun r =
        runCli("simulate --preset mini --subjects 5 --seed 7 --quiet --out \"" + session + "\"");
    ASSERT_EQ(r.code, 0) << r.output;
    ASSERT_EQ(runCli("events auto \"" + session + "\"").code, 0);
    r = runCli("process \"" + session + "\" --out \"" + out + "\" --quiet");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(firstLine(out + "/spm.csv"), "movement,joint,method,axis,n,fwhm,threshold,percent,t");
    EXPECT_EQ(firstLine(out + "/spm_clusters.csv"),
              "movement,joint,method,axis,start_percent,end_percent,p");
    const std::string cmd = std::string("/usr/bin/python3 \"") + KINFRAME_FIXTURES_DIR +
                            "/check_agreement_exports.py\" \"" + out + "\" 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string text;
    char buf[4096];
    size_t n = 0;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) {
        text.append(buf, n);
    }
    EXPECT_EQ(pclose(p), 0) << text;
    EXPECT_NE(text.find("90 cells recomputed, 0 mismatches"), std::string::npos) << text;
}

namespace {
// A 5-subject mini session with its events, simulated once per test into dir/session.
std::string makeFiveSubjects(const std::string& dir) {
    const std::string session = dir + "/session";
    EXPECT_EQ(
        runCli("simulate --preset mini --subjects 5 --seed 4 --quiet --out \"" + session + "\"")
            .code,
        0);
    EXPECT_EQ(runCli("events auto \"" + session + "\"").code, 0);
    return session;
}

// Every file of folder a equal, byte for byte, to the same file of b, and the same names.
void expectSameExports(const std::string& a, const std::string& b) {
    size_t files = 0;
    for (const auto& e : fs::directory_iterator(a)) {
        const std::string name = e.path().filename().string();
        const auto x = kinframe::util::readWholeFile(e.path().string());
        const auto y = kinframe::util::readWholeFile(b + "/" + name);
        ASSERT_TRUE(x.ok() && y.ok()) << name;
        EXPECT_TRUE(*x == *y) << name << " differs between " << a << " and " << b;
        ++files;
    }
    EXPECT_EQ(files, static_cast<size_t>(
                         std::distance(fs::directory_iterator(b), fs::directory_iterator())));
    EXPECT_EQ(files, 9u); // the eight CSV files and summary.json
}

std::string runShell(const std::string& cmd) {
    std::string out;
    FILE* p = popen(("{ " + cmd + "; } 2>&1").c_str(), "r");
    char buf[4096];
    size_t n = 0;
    while (p != nullptr && (n = fread(buf, 1, sizeof buf, p)) > 0) {
        out.append(buf, n);
    }
    if (p != nullptr) {
        pclose(p);
    }
    return out;
}
} // namespace

// The prepared-trial cache: a second run reads every trial from it and writes the same exports;
// an edited recording re-prepares only its trial; a damaged cache file is ignored with a warning.
TEST(CliCache, OnlyTheTrialWhoseInputChangedIsPreparedAgain) {
    const std::string dir = tempDir("cache");
    const std::string session = makeFiveSubjects(dir);
    const std::string cache = dir + "/cache";
    const std::string env = "KINFRAME_CACHE_DIR=\"" + cache + "\" ";
    const std::string cli = env + "\"" + std::string(KINFRAME_CLI_EXE) + "\"";
    auto process = [&](const std::string& out, const std::string& extra = "") {
        return runShell(cli + " process \"" + session + "\" --out \"" + dir + "/" + out +
                        "\" --quiet --timing " + extra);
    };
    std::string r = process("fresh", "--no-cache");
    EXPECT_NE(r.find("cache 0 read, 0 prepared, analysis tables computed"), std::string::npos) << r;
    EXPECT_FALSE(fs::exists(cache));
    r = process("first");
    EXPECT_NE(r.find("cache 0 read, 35 prepared, analysis tables computed"), std::string::npos)
        << r; // 5 statics, 30 trials
    r = process("second");
    // The analysis tables too come from the cache, and the exports are a fresh run's.
    EXPECT_NE(r.find("cache 35 read, 0 prepared, analysis tables read"), std::string::npos) << r;
    expectSameExports(dir + "/fresh", dir + "/second");

    // Other analysis settings: other tables, computed; the same settings again: read.
    r = process("method", "--method R_forearm=EB");
    EXPECT_NE(r.find("analysis tables computed"), std::string::npos) << r;
    r = process("method_again", "--method R_forearm=EB");
    EXPECT_NE(r.find("analysis tables read"), std::string::npos) << r;
    expectSameExports(dir + "/method", dir + "/method_again");
    EXPECT_NE(*kinframe::util::readWholeFile(dir + "/method/stats.csv"),
              *kinframe::util::readWholeFile(dir + "/second/stats.csv"));

    // An excluded subject (kinframe.json) changes the data the tables are of, not a trial file.
    const std::string editsPath = session + "/kinframe.json";
    auto edits = kinframe::io::loadEdits(editsPath);
    ASSERT_TRUE(edits.ok()) << edits.error().str();
    const kinframe::io::Edits before = *edits;
    edits->excludedSubjects.push_back("S05");
    ASSERT_TRUE(kinframe::io::saveEdits(*edits, editsPath).ok());
    r = process("excluded");
    EXPECT_NE(r.find("cache 35 read, 0 prepared, analysis tables computed"), std::string::npos)
        << r;
    r = process("excluded_fresh", "--no-cache");
    expectSameExports(dir + "/excluded_fresh", dir + "/excluded");
    ASSERT_TRUE(kinframe::io::saveEdits(before, editsPath).ok());
    r = process("restored");
    EXPECT_NE(r.find("analysis tables computed"), std::string::npos) << r;

    // A damaged analysis cache: a warning that names it, the tables computed, same exports.
    const std::string tablesFile = [&] {
        for (const auto& e : fs::recursive_directory_iterator(cache)) {
            if (e.path().filename().string() == "analysis.tables") {
                return e.path().string();
            }
        }
        return std::string();
    }();
    ASSERT_FALSE(tablesFile.empty());
    {
        std::fstream f(tablesFile, std::ios::in | std::ios::out | std::ios::binary);
        const auto middle = static_cast<std::streamoff>(fs::file_size(tablesFile) / 2);
        f.seekg(middle);
        const int byte = f.get();
        f.seekp(middle);
        f.put(static_cast<char>(byte ^ 0xff)); // one byte of the payload changed, the size kept
    }
    r = process("tables_damaged");
    EXPECT_NE(r.find(tablesFile + ": ignored (damaged cache file"), std::string::npos) << r;
    EXPECT_NE(r.find("analysis tables computed"), std::string::npos) << r;
    expectSameExports(dir + "/fresh", dir + "/tables_damaged");

    // One MB file edited in place (a sample moved by 1 mm, the size kept): that trial only.
    const std::string mb = session + "/S03/knee_flexion/2/mb.tsv";
    auto text = kinframe::util::readWholeFile(mb);
    ASSERT_TRUE(text.ok()) << mb;
    std::string edited = *text;
    const size_t line = edited.find('\n', edited.size() / 2) + 1;
    const size_t tab = edited.find('\t', edited.find('\t', line) + 1) + 1; // a coordinate
    ASSERT_TRUE(std::isdigit(static_cast<unsigned char>(edited[tab + 1])) || edited[tab] == '-' ||
                std::isdigit(static_cast<unsigned char>(edited[tab])));
    size_t digit = tab;
    while (!std::isdigit(static_cast<unsigned char>(edited[digit]))) {
        ++digit;
    }
    edited[digit] = edited[digit] == '9' ? '8' : static_cast<char>(edited[digit] + 1);
    ASSERT_TRUE(kinframe::util::writeFileAtomically(mb, edited).ok());
    r = process("edited");
    EXPECT_NE(r.find("cache 34 read, 1 prepared"), std::string::npos) << r;

    // A damaged cache file: a warning that names it, the trial prepared again, same exports.
    std::string victim;
    for (const auto& e : fs::recursive_directory_iterator(cache)) {
        if (e.path().filename().string() == "S01~elbow_flexion~1.trial") {
            victim = e.path().string();
        }
    }
    ASSERT_FALSE(victim.empty());
    fs::resize_file(victim, fs::file_size(victim) / 2);
    r = process("repaired");
    EXPECT_NE(r.find(victim + ": ignored (damaged cache file"), std::string::npos) << r;
    EXPECT_NE(r.find("cache 34 read, 1 prepared"), std::string::npos) << r;
    expectSameExports(dir + "/edited", dir + "/repaired");

    // Every trial file of another version (its first byte changed): three named, then how many
    // more, not one line per file.
    size_t changed = 0;
    for (const auto& e : fs::recursive_directory_iterator(cache)) {
        if (e.path().extension() == ".trial") {
            auto bytes = kinframe::util::readWholeFile(e.path().string());
            ASSERT_TRUE(bytes.ok());
            std::string other = *bytes;
            other[0] = other[0] == 'X' ? 'Y' : 'X';
            ASSERT_TRUE(kinframe::util::writeFileAtomically(e.path().string(), other).ok());
            ++changed;
        }
    }
    ASSERT_GT(changed, 4u);
    r = process("other_version");
    size_t named = 0;
    for (size_t at = r.find(".trial: ignored ("); at != std::string::npos;
         at = r.find(".trial: ignored (", at + 1)) {
        ++named;
    }
    EXPECT_EQ(named, 3u) << r;
    EXPECT_NE(r.find("… and " + std::to_string(changed - 3) + " more files: ignored ("),
              std::string::npos)
        << r;
    expectSameExports(dir + "/edited", dir + "/other_version");
}

// Three shards run by GNU parallel, merged: the exports of a single run, byte for byte.
TEST(CliShards, ThreeShardsWithGnuParallelMergeIntoASingleRun) {
    const std::string dir = tempDir("shards");
    const std::string session = makeFiveSubjects(dir);
    const std::string env = "KINFRAME_CACHE_DIR=\"" + dir + "/cache\" ";
    const std::string cli = env + "\"" + std::string(KINFRAME_CLI_EXE) + "\"";
    std::string r = runShell(cli + " process \"" + session + "\" --out \"" + dir +
                             "/single\" --quiet --no-cache --timing");
    ASSERT_TRUE(fs::exists(dir + "/single/summary.json")) << r;
    // A single run analyses one movement after the other; every movement at once, the same.
    EXPECT_NE(r.find("analysis tables computed, movement by movement"), std::string::npos) << r;
    r = runShell(cli + " process \"" + session + "\" --out \"" + dir +
                 "/whole\" --quiet --no-cache --timing --whole-cohort");
    EXPECT_NE(r.find("analysis tables computed;"), std::string::npos) << r;
    expectSameExports(dir + "/single", dir + "/whole");
    r = runShell(env + "parallel --halt now,fail=1 \"" + std::string(KINFRAME_CLI_EXE) +
                 "\" process \"" + session + "\" --shard {}/3 --out \"" + dir +
                 "/part{}\" --quiet --no-cache ::: 1 2 3; echo exit=$?");
    ASSERT_NE(r.find("exit=0"), std::string::npos) << r;
    // Subjects [⌊(I−1)·5/3⌋, ⌊I·5/3⌋): S01 | S02 S03 | S04 S05.
    const auto part2 =
        nlohmann::json::parse(*kinframe::util::readWholeFile(dir + "/part2/part.json"));
    EXPECT_EQ(part2.at("subjects"), nlohmann::json({"S02", "S03"}));
    r = runShell(cli + " merge \"" + dir + "/part1\" \"" + dir + "/part2\" \"" + dir +
                 "/part3\" --out \"" + dir + "/merged\" --quiet; echo exit=$?");
    EXPECT_NE(r.find("exit=0"), std::string::npos) << r;
    EXPECT_EQ(r.find("prepared again"), std::string::npos) << r; // all from the parts
    expectSameExports(dir + "/single", dir + "/merged");

    // A missing or repeated shard is refused.
    r = runShell(cli + " merge \"" + dir + "/part1\" \"" + dir + "/part3\" --out \"" + dir +
                 "/bad\"; echo exit=$?");
    EXPECT_NE(r.find("shard 2/3 is missing"), std::string::npos) << r;
    EXPECT_NE(r.find("exit=1"), std::string::npos) << r;
    r = runShell(cli + " process \"" + session + "\" --shard 4/3 --out \"" + dir +
                 "/bad\"; echo exit=$?");
    EXPECT_NE(r.find("--shard expects I/N"), std::string::npos) << r;
    EXPECT_NE(r.find("exit=2"), std::string::npos) << r;
}

// The filter settings reproduce a run: process uses kinframe.json's wavelet, levels and cluster
// fit (summary.json says which), and a flag overrides them for that run only.
TEST(CliProcess, TheFilterSettingsOfKinframeJsonApplyAndAFlagOverridesThem) {
    const std::string dir = tempDir("filter_settings_session");
    fs::remove_all(dir);
    fs::copy(kMini, dir, fs::copy_options::recursive);
    fs::remove_all(dir + "/.kinframe-cache");
    auto edits = kinframe::io::loadEdits(dir + "/kinframe.json");
    ASSERT_TRUE(edits.ok());
    edits->settings.kinectLevel = 6;
    edits->settings.clusterFit = "svd";
    ASSERT_TRUE(kinframe::io::saveEdits(*edits, dir + "/kinframe.json").ok());
    auto settingsOf = [&](const std::string& flags) {
        const std::string out = dir + "/out";
        const CliRun r =
            runCli("process \"" + dir + "\" --out \"" + out + "\" --quiet --no-cache " + flags);
        EXPECT_EQ(r.code, 0) << r.output;
        return nlohmann::json::parse(*kinframe::util::readWholeFile(out + "/summary.json"))
            .at("settings");
    };
    const nlohmann::json fromFile = settingsOf("");
    EXPECT_EQ(fromFile.at("kinect_level"), 6);
    EXPECT_EQ(fromFile.at("mb_level"), 3);
    EXPECT_EQ(fromFile.at("wavelet"), "db4");
    EXPECT_EQ(fromFile.at("butterworth_cutoff_hz"), "auto");
    EXPECT_EQ(fromFile.at("cluster_fit"), "svd");
    const nlohmann::json overridden = settingsOf("--kinect-level 4 --cluster-fit basis3");
    EXPECT_EQ(overridden.at("kinect_level"), 4);
    EXPECT_EQ(overridden.at("cluster_fit"), "basis3");
    auto after = kinframe::io::loadEdits(dir + "/kinframe.json");
    ASSERT_TRUE(after.ok());
    EXPECT_EQ(after->settings.kinectLevel, 6) << "a flag is for that run, not saved";
}

// `process --kinect-level 6 --save-settings` writes the run's settings into kinframe.json, so a
// plain `process` afterwards gives the same stats.csv; the Butterworth cut-off is a setting too
// (auto or Hz), and a bad value is a usage error.
TEST(CliProcess, SaveSettingsReproducesTheRunAndTheButterworthCutOffIsASetting) {
    const std::string dir = tempDir("save_settings_session");
    fs::remove_all(dir);
    fs::copy(kMini, dir, fs::copy_options::recursive);
    fs::remove_all(dir + "/.kinframe-cache");
    {
        kinframe::io::Edits chosen; // a method choice that --save-settings must leave alone
        kinframe::SegmentSettings arm;
        arm.method = kinframe::Method::EB;
        chosen.methods["R_arm"] = arm;
        ASSERT_TRUE(kinframe::io::saveEdits(chosen, dir + "/kinframe.json").ok());
    }
    const std::string a = dir + "/out_a", b = dir + "/out_b", plain = dir + "/out_plain";
    const CliRun before =
        runCli("process \"" + dir + "\" --out \"" + plain + "\" --quiet --no-cache");
    ASSERT_EQ(before.code, 0) << before.output;
    const CliRun saved = runCli("process \"" + dir + "\" --out \"" + a +
                                "\" --quiet --no-cache --kinect-level 6 --save-settings");
    ASSERT_EQ(saved.code, 0) << saved.output;
    auto edits = kinframe::io::loadEdits(dir + "/kinframe.json");
    ASSERT_TRUE(edits.ok());
    EXPECT_EQ(edits->settings.kinectLevel, 6);
    ASSERT_EQ(edits->methods.count("R_arm"), 1u) << "the method choices stay";
    EXPECT_EQ(edits->methods.at("R_arm").method, kinframe::Method::EB);
    const CliRun again = runCli("process \"" + dir + "\" --out \"" + b + "\" --quiet --no-cache");
    ASSERT_EQ(again.code, 0) << again.output;
    EXPECT_EQ(*kinframe::util::readWholeFile(a + "/stats.csv"),
              *kinframe::util::readWholeFile(b + "/stats.csv"));
    EXPECT_NE(*kinframe::util::readWholeFile(plain + "/stats.csv"),
              *kinframe::util::readWholeFile(b + "/stats.csv"))
        << "level 6 must change the numbers, or the test proves nothing";
    // A fixed Butterworth cut-off, saved, differs from residual analysis and is in summary.json.
    const std::string c = dir + "/out_c", d = dir + "/out_d";
    ASSERT_EQ(runCli("process \"" + dir + "\" --out \"" + c +
                     "\" --quiet --no-cache --filter butterworth")
                  .code,
              0);
    ASSERT_EQ(runCli("process \"" + dir + "\" --out \"" + d +
                     "\" --quiet --no-cache --filter butterworth --butterworth-cutoff 3 "
                     "--save-settings")
                  .code,
              0);
    EXPECT_NE(*kinframe::util::readWholeFile(c + "/stats.csv"),
              *kinframe::util::readWholeFile(d + "/stats.csv"));
    const auto summary =
        nlohmann::json::parse(*kinframe::util::readWholeFile(d + "/summary.json")).at("settings");
    EXPECT_EQ(summary.at("butterworth_cutoff_hz"), 3.0);
    EXPECT_EQ(summary.at("filter"), "butterworth");
    auto reloaded = kinframe::io::loadEdits(dir + "/kinframe.json");
    ASSERT_TRUE(reloaded.ok());
    EXPECT_DOUBLE_EQ(reloaded->settings.butterworthCutoffHz, 3.0);
    EXPECT_EQ(reloaded->settings.filter, "butterworth");
    const CliRun bad =
        runCli("process \"" + dir + "\" --out \"" + c + "\" --quiet --butterworth-cutoff 70");
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.output.find("below 50"), std::string::npos) << bad.output;
}

TEST(CliProcess, MethodSetsTheSelectedRowsAndBadNamesAreUsageErrors) {
    const std::string out = tempDir("process_method");
    const CliRun r = runCli("process \"" + kMini + "\" --out \"" + out +
                            "\" --quiet --method R_forearm=EB --method R_arm=EB");
    ASSERT_EQ(r.code, 0) << r.output;
    const auto rows = statsRows(out + "/stats.csv");
    size_t compared = 0;
    for (const char* axis : {"xi", "zeta", "eta"}) {
        const std::string m = std::string("elbow_flexion,R_elbow,");
        ASSERT_TRUE(rows.count(m + "selected," + axis)) << m;
        EXPECT_EQ(rows.at(m + "selected," + axis), rows.at(m + "EB," + axis)) << axis;
        EXPECT_NE(rows.at(m + "selected," + axis), rows.at(m + "TP," + axis)) << axis;
        // The shoulder joins the chest (TP) and the arm (EB): neither row, but no longer TP's.
        const std::string s = std::string("shoulder_flexion,R_shoulder,");
        EXPECT_NE(rows.at(s + "selected," + axis), rows.at(s + "TP," + axis)) << axis;
        compared += 2;
    }
    EXPECT_EQ(compared, 6u);
    for (const char* bad :
         {"--method elbow=EB", "--method R_forearm=XX", "--method R_forearm", "--euler QQQ"}) {
        const CliRun b = runCli("process \"" + kMini + "\" --out \"" + out + "\" --quiet " + bad);
        EXPECT_EQ(b.code, 2) << bad << "\n" << b.output;
    }
    const CliRun missing =
        runCli("process \"" + kTemp + "/no_such_session\" --out \"" + out + "\" --quiet");
    EXPECT_EQ(missing.code, 1) << missing.output;
    EXPECT_NE(missing.output.find("no_such_session"), std::string::npos) << missing.output;
}

TEST(CliEvents, AutoProposesEventsForEveryTrialIntoKinframeJson) {
    const std::string dir = tempDir("events_auto");
    fs::copy(kMini, dir, fs::copy_options::recursive);
    fs::remove(dir + "/kinframe.json");
    const CliRun r = runCli("events auto \"" + dir + "\"");
    ASSERT_EQ(r.code, 0) << r.output;
    const auto text = kinframe::util::readWholeFile(dir + "/kinframe.json");
    ASSERT_TRUE(text.ok()) << r.output;
    const auto j = nlohmann::json::parse(*text);
    ASSERT_EQ(j["events"].size(), 6u) << *text;
    for (const auto& [key, ev] : j["events"].items()) {
        EXPECT_EQ(ev["source"], "auto") << key;
        ASSERT_TRUE(ev.contains("mb")) << key;
        EXPECT_LT(ev["mb"][0].get<double>(), ev["mb"][1].get<double>()) << key;
        EXPECT_TRUE(ev.contains("kinect1")) << key;
    }
}

TEST(CliSimulate, WritesTheMiniPresetAsCommitted) {
    const std::string dir = tempDir("simulate_mini");
    const CliRun r = runCli("simulate --preset mini --out \"" + dir + "\"");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(*kinframe::util::readWholeFile(dir + "/session.json"),
              *kinframe::util::readWholeFile(kMini + "/session.json"));
    EXPECT_EQ(*kinframe::util::readWholeFile(dir + "/S01/knee_flexion/2/mb.tsv"),
              *kinframe::util::readWholeFile(kMini + "/S01/knee_flexion/2/mb.tsv"));
    const CliRun bad = runCli("simulate --preset nonsense --out \"" + dir + "\"");
    EXPECT_EQ(bad.code, 2) << bad.output;
}

TEST(CliInfo, JsonOnEveryFormat) {
    const fs::path real = KINFRAME_REAL_SAMPLES_DIR;
    if (!fs::exists(real)) {
        GTEST_SKIP() << "real samples not found: " << real;
    }
    // File → format and what its labels carry.
    const std::map<std::string, std::pair<std::string, std::string>> expected = {
        {"qtm_tsv/reiv27_Measurement1.tsv", {"qtm-tsv", "positions"}},
        {"qtm_6d/imusim_stand_6D.tsv", {"qtm-6d", "6-DoF bodies (position and rotation)"}},
        {"c3d/btk_Eb015pi.c3d", {"c3d", "positions"}},
        {"trc/btk_Gait.trc", {"trc", "positions"}},
        {"kinect/labanotation_Ges01_wavehand.csv", {"kinectreader-csv", "positions"}},
        {"kinect/S001C001P001R001A011.skeleton",
         {"ntu-skeleton", "positions and joint orientations"}},
        {"kinect/khokhlova_JointsInfo_withZeros.txt",
         {"kinect-sdk-text", "positions and joint orientations"}},
        {"keraal/G3-Kinect-ELK-P1T1-Unknown-C-0.txt",
         {"keraal-kinect", "positions and joint orientations"}},
        {"keraal/G3-Vicon-ELK-P1T1-Unknown-C-0.txt",
         {"keraal-vicon", "6-DoF bodies (position and rotation)"}},
    };
    for (const auto& [file, want] : expected) {
        const CliRun r = runCli("info --json \"" + (real / file).string() + "\"");
        ASSERT_EQ(r.code, 0) << file << "\n" << r.output;
        const auto j = nlohmann::json::parse(r.output);
        EXPECT_EQ(j["format"], want.first) << file;
        EXPECT_EQ(j["content"], want.second) << file;
        EXPECT_GT(j["frames"].get<int>(), 0) << file;
    }
    const CliRun k = runCli("info --json \"" + kMini + "/S01/static/kinect1.csv\"");
    ASSERT_EQ(k.code, 0) << k.output;
    EXPECT_EQ(nlohmann::json::parse(k.output)["format"], "kinframe-kinect");
}

// README "A real recording": import, events auto and process on the KERAAL pair as a user
// types them; every export carries KS, the geodesic columns and the trial's lag.
TEST(CliImport, KeraalThenEventsThenProcessWritesEveryExport) {
    const std::string keraal = std::string(KINFRAME_REAL_SAMPLES_DIR) + "/keraal";
    if (!std::filesystem::exists(keraal)) {
        GTEST_SKIP() << "real sample not found: " << keraal;
    }
    const std::string dir = tempDir("import_keraal");
    const std::string session = dir + "/elk";
    const CliRun imp = runCli("import keraal \"" + keraal + "\" --out \"" + session + "\"");
    ASSERT_EQ(imp.code, 0) << imp.output;
    EXPECT_NE(imp.output.find("1 subject(s), 1 trial(s), 1 exercise(s)"), std::string::npos);
    // A second import does not replace the session unasked.
    EXPECT_EQ(runCli("import keraal \"" + keraal + "\" --out \"" + session + "\"").code, 1);
    const CliRun ev = runCli("events auto \"" + session + "\"");
    ASSERT_EQ(ev.code, 0) << ev.output;
    EXPECT_NE(ev.output.find("proposed events for 1 trials"), std::string::npos) << ev.output;
    const std::string out = dir + "/out";
    const CliRun pr = runCli("process \"" + session + "\" --out \"" + out + "\" --quiet");
    ASSERT_EQ(pr.code, 0) << pr.output;
    EXPECT_NE(firstLine(out + "/stats.csv").find(",geo_mean,geo_sd"), std::string::npos);
    const auto stats = kinframe::util::readWholeFile(out + "/stats.csv");
    ASSERT_TRUE(stats.ok());
    EXPECT_NE(stats->find("ELK,R_elbow,KS,xi,"), std::string::npos);
    EXPECT_NE(stats->find("ELK,L_shoulder,KS,eta,"), std::string::npos);
    const std::string qHeader = firstLine(out + "/quality.csv");
    EXPECT_NE(qHeader.find(",kinect_lag_s,reference,warnings"), std::string::npos) << qHeader;
    const auto quality = kinframe::util::readWholeFile(out + "/quality.csv");
    ASSERT_TRUE(quality.ok());
    EXPECT_NE(quality->find(",anchored to Kinect,"), std::string::npos);
    EXPECT_NE(quality->find("bodies left_arm and left_forearm look swapped"), std::string::npos);
    const auto summary =
        nlohmann::json::parse(*kinframe::util::readWholeFile(out + "/summary.json"));
    ASSERT_EQ(summary.at("trials").size(), 1u);
    EXPECT_TRUE(summary.at("trials")[0].at("lag_refined").get<bool>());
    EXPECT_LT(std::abs(summary.at("trials")[0].at("kinect_lag_s").get<double>()), 0.2);
}

// Events that always process: the KERAAL pair as shipped and with either recording trimmed at
// either end (so that the two no longer start or end together) goes through import keraal,
// events auto and process; where the lag would put the Kinect events outside the Kinect
// recording, they are clamped and the trial's warnings say so. Every exported RMSE is at most
// 180° (differences on one branch).
TEST(CliImport, KeraalEventsAutoThenProcessSucceedWithEitherStreamTrimmed) {
    const std::string keraal = std::string(KINFRAME_REAL_SAMPLES_DIR) + "/keraal";
    if (!std::filesystem::exists(keraal)) {
        GTEST_SKIP() << "real sample not found: " << keraal;
    }
    struct Case {
        std::string name;
        std::string file; // "Kinect" or "Vicon"; "" for the pair as shipped
        int dropStart = 0, dropEnd = 0;
        bool clamped = false; // where the lag must have been clamped
    };
    const std::vector<Case> cases = {{"as_shipped", "", 0, 0, false},
                                     {"kinect_end", "Kinect", 0, 40, true},
                                     {"kinect_start", "Kinect", 40, 0, true},
                                     {"vicon_end", "Vicon", 0, 80, false},
                                     {"vicon_start", "Vicon", 80, 0, true}};
    int clampedSeen = 0;
    for (const Case& c : cases) {
        const std::string dir = tempDir("keraal_trim_" + c.name);
        fs::create_directories(dir + "/in");
        for (const auto& e : fs::directory_iterator(keraal)) {
            const std::string name = e.path().filename().string();
            std::ifstream in(e.path());
            std::vector<std::string> lines;
            for (std::string l; std::getline(in, l);) {
                lines.push_back(l);
            }
            size_t from = 0, to = lines.size();
            if (!c.file.empty() && name.find("-" + c.file + "-") != std::string::npos) {
                from = static_cast<size_t>(c.dropStart);
                to -= static_cast<size_t>(c.dropEnd);
            }
            std::ofstream out(dir + "/in/" + name);
            for (size_t i = from; i < to; ++i) {
                out << lines[i] << '\n';
            }
        }
        const std::string session = dir + "/session", out = dir + "/out";
        ASSERT_EQ(runCli("import keraal \"" + dir + "/in\" --out \"" + session + "\"").code, 0);
        const CliRun ev = runCli("events auto \"" + session + "\"");
        ASSERT_EQ(ev.code, 0) << c.name << ": " << ev.output;
        const CliRun pr = runCli("process \"" + session + "\" --out \"" + out + "\" --quiet");
        ASSERT_EQ(pr.code, 0) << c.name << ": " << pr.output;
        const auto quality = kinframe::util::readWholeFile(out + "/quality.csv");
        ASSERT_TRUE(quality.ok());
        const bool clamped = quality->find("events clamped to the recordings") != std::string::npos;
        if (c.clamped) {
            EXPECT_TRUE(clamped) << c.name;
        }
        clampedSeen += clamped ? 1 : 0;
        const auto stats = kinframe::util::readWholeFile(out + "/stats.csv");
        ASSERT_TRUE(stats.ok());
        std::stringstream rows(*stats);
        std::string row;
        std::getline(rows, row);
        while (std::getline(rows, row)) {
            std::vector<std::string> f;
            std::stringstream ss(row);
            for (std::string x; std::getline(ss, x, ',');) {
                f.push_back(x);
            }
            ASSERT_GT(f.size(), 6u);
            if (!f[6].empty()) {
                EXPECT_LE(std::stod(f[6]), 180.0) << c.name << ": " << row;
            }
        }
    }
    EXPECT_GE(clampedSeen, 3);
}

// Rough edges of the command line and of session.json mistakes: each says what is wrong and
// what would be right, never a raw library message.
TEST(CliRoughEdges, UnknownCommandLowercaseMethodAndSessionMistakesSayWhat) {
    const CliRun unknown = runCli("frobnicate");
    EXPECT_EQ(unknown.code, 2) << unknown.output;
    EXPECT_NE(unknown.output.find("unknown command \"frobnicate\""), std::string::npos)
        << unknown.output;
    EXPECT_NE(unknown.output.find("process"), std::string::npos) << unknown.output;

    // Method names in any case.
    const std::string out = tempDir("lowercase_method");
    const CliRun lower = runCli("process \"" + kMini + "\" --out \"" + out +
                                "\" --quiet --no-cache --method arm=tp --method R_forearm=eb");
    EXPECT_EQ(lower.code, 0) << lower.output;

    // A copy of the mini session whose session.json is edited.
    auto edited = [&](const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
        const std::string dir = tempDir(name);
        fs::copy(kMini, dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
        auto j = nlohmann::json::parse(*kinframe::util::readWholeFile(dir + "/session.json"));
        edit(j);
        std::ofstream(dir + "/session.json") << j.dump(2);
        return dir;
    };
    const std::string misspelt = edited("misspelt_subjects", [](nlohmann::json& j) {
        j["subjets"] = j["subjects"];
        j.erase("subjects");
    });
    const CliRun a = runCli("process \"" + misspelt + "\" --out \"" + misspelt + "/out\" --quiet");
    EXPECT_EQ(a.code, 1);
    EXPECT_NE(a.output.find("\"subjects\""), std::string::npos) << a.output;
    EXPECT_NE(a.output.find("subjets"), std::string::npos) << a.output;
    EXPECT_EQ(a.output.find("json.exception"), std::string::npos) << a.output;

    const std::string model =
        edited("unknown_model", [](nlohmann::json& j) { j["model"] = "thesys"; });
    const CliRun b = runCli("process \"" + model + "\" --out \"" + model + "/out\" --quiet");
    EXPECT_EQ(b.code, 1);
    EXPECT_NE(b.output.find("thesys"), std::string::npos) << b.output;
    EXPECT_NE(b.output.find("isb, plugin_gait, thesis"), std::string::npos) << b.output;

    const std::string cluster = edited("unknown_cluster", [](nlohmann::json& j) {
        auto movements = nlohmann::json::parse(
            *kinframe::util::readWholeFile(kinframe::getDefaultMovementsPath()))["movements"];
        for (auto& m : movements) {
            if (m["id"] == "knee_flexion") {
                m["mb_cluster"] = "RFX";
            }
        }
        j["movements"] = movements;
    });
    const CliRun c = runCli("events auto \"" + cluster + "\"");
    EXPECT_EQ(c.code, 1);
    EXPECT_NE(c.output.find("\"RFX\""), std::string::npos) << c.output;
    EXPECT_NE(c.output.find("session.json"), std::string::npos) << c.output;
    EXPECT_NE(c.output.find("RSK"), std::string::npos) << c.output; // a cluster it could be
}

// A movement that analyses several joints (KERAAL ELK: both shoulders and elbows): the exports
// are the same whether the session is analysed movement by movement (the default), from the
// caches a first run wrote, or as a whole cohort; quality.csv's angle_jumps counts every
// analysed joint in each.
TEST(CliProcess, StreamedCachedAndWholeCohortExportsAgreeOnAMultiJointMovement) {
    const std::string keraal = std::string(KINFRAME_REAL_SAMPLES_DIR) + "/keraal";
    if (!std::filesystem::exists(keraal)) {
        GTEST_SKIP() << "real sample not found: " << keraal;
    }
    const std::string dir = tempDir("keraal_paths");
    const std::string session = dir + "/elk";
    ASSERT_EQ(runCli("import keraal \"" + keraal + "\" --out \"" + session + "\"").code, 0);
    ASSERT_EQ(runCli("events auto \"" + session + "\"").code, 0);
    std::vector<std::string> quality, stats;
    for (const char* flags : {"", "", " --whole-cohort", " --no-cache"}) {
        const std::string out = dir + "/out" + std::to_string(quality.size());
        const CliRun r =
            runCli("process \"" + session + "\" --out \"" + out + "\" --quiet" + flags);
        ASSERT_EQ(r.code, 0) << flags << ": " << r.output;
        quality.push_back(*kinframe::util::readWholeFile(out + "/quality.csv"));
        stats.push_back(*kinframe::util::readWholeFile(out + "/stats.csv"));
    }
    for (size_t i = 1; i < quality.size(); ++i) {
        EXPECT_EQ(quality[i], quality[0]) << "run " << i;
        EXPECT_EQ(stats[i], stats[0]) << "run " << i;
    }
}

// `export … --to mot` writes one trial's curves as OpenSim storage; KinFrame's own reader opens
// it again with the very curves of curves.csv (to its 6 decimals), columns named
// JOINT_AXIS_SYSTEM; a wrong extension is a usage error.
TEST(CliExport, AMotOfOneTrialOpensAgainWithTheSameCurves) {
    const std::string dir = tempDir("export_mot");
    fs::remove_all(dir);
    fs::copy(kMini, dir, fs::copy_options::recursive);
    const CliRun p = runCli("process \"" + dir + "\" --out \"" + dir + "/out\" --quiet");
    ASSERT_EQ(p.code, 0) << p.output;
    const std::string mot = dir + "/knee.mot";
    const CliRun e =
        runCli("export \"" + dir + "\" --trial S01/knee_flexion/1 --to mot --out \"" + mot + "\"");
    ASSERT_EQ(e.code, 0) << e.output;
    auto t = kinframe::io::readOpenSimStorage(mot);
    ASSERT_TRUE(t.ok()) << t.error().str();
    EXPECT_EQ(t->rowCount(), 101u);
    EXPECT_TRUE(t->inDegrees);
    const int mbCol = t->findColumn("R_knee_xi_mb");
    const int tpCol = t->findColumn("R_knee_xi_TP");
    ASSERT_GE(mbCol, 0);
    ASSERT_GE(tpCol, 0);
    EXPECT_LT(t->findColumn("R_knee_xi_IK"), 0) << "no angles file: the n/a IK row is left out";
    // The same numbers as curves.csv's rows of that trial.
    size_t compared = 0;
    std::ifstream curves(dir + "/out/curves.csv");
    std::string line;
    while (std::getline(curves, line)) {
        for (const auto& [system, method, col] :
             {std::tuple<std::string, std::string, int>{"mb", "", mbCol},
              {"kinect", "TP", tpCol}}) {
            const std::string prefix =
                "S01,knee_flexion,1,R_knee," + system + "," + method + ",xi,";
            if (line.rfind(prefix, 0) != 0) {
                continue;
            }
            const std::string rest = line.substr(prefix.size());
            const size_t percent = std::stoul(rest.substr(0, rest.find(',')));
            const double v = std::stod(rest.substr(rest.find(',') + 1));
            EXPECT_NEAR(t->at(percent, static_cast<size_t>(col)), v, 1e-4) << line;
            ++compared;
        }
    }
    EXPECT_EQ(compared, 202u);
    EXPECT_EQ(runCli("export \"" + dir + "\" --trial S01/knee_flexion/1 --to mot --out \"" + dir +
                     "/knee.txt\"")
                  .code,
              2);
    const CliRun none = runCli(
        "export \"" + dir + "\" --trial S09/knee_flexion/1 --to sto --out \"" + dir + "/x.sto\"");
    EXPECT_EQ(none.code, 1);
    EXPECT_NE(none.output.find("no trial S09/knee_flexion/1"), std::string::npos) << none.output;
}

// `export … --to c3d` writes one trial's markers and the chosen Kinect's joints as C3D points:
// KinFrame's own C3D reader opens it; the markers lie where the marker file has them (after the
// low-pass filter, within a few mm) and the Kinect knee near the marker-based knee.
TEST(CliExport, AC3dOfOneTrialHoldsTheMarkersAndTheKinectJoints) {
    const std::string dir = tempDir("export_c3d");
    fs::remove_all(dir);
    fs::copy(kMini, dir, fs::copy_options::recursive);
    const std::string c3d = dir + "/knee.c3d";
    const CliRun e =
        runCli("export \"" + dir + "\" --trial S01/knee_flexion/1 --to c3d --out \"" + c3d + "\"");
    ASSERT_EQ(e.code, 0) << e.output;
    auto r = kinframe::io::readRecording(c3d);
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->format, "c3d");
    EXPECT_NEAR(r->rateHz, 100.0, 1e-9);
    auto find = [&](const std::string& name) {
        const auto it = std::find(r->labels.begin(), r->labels.end(), name);
        return it == r->labels.end() ? -1 : static_cast<int>(it - r->labels.begin());
    };
    const int kneeK = find("K_KneeRight");
    ASSERT_GE(kneeK, 0) << "the Kinect joints as points";
    // The session's own marker file, read as it is.
    auto session = kinframe::io::loadSession(dir);
    ASSERT_TRUE(session.ok());
    std::string mbPath;
    for (const auto& t : session->subjects.at(0).trials) {
        if (t.movement == "knee_flexion" && t.repetition == 1) {
            mbPath = t.mb;
        }
    }
    auto raw = kinframe::io::readRecording(mbPath);
    ASSERT_TRUE(raw.ok()) << raw.error().str();
    const std::string marker = raw->labels.at(0);
    const int m = find(marker);
    ASSERT_GE(m, 0) << marker;
    double worst = 0;
    int compared = 0;
    for (size_t f = 0; f < raw->frameCount(); f += 10) {
        const double t = raw->times[f];
        const double pos = (t - r->times.front()) * 100.0;
        if (pos < 5 || pos > static_cast<double>(r->frameCount()) - 6 || raw->isMissing(f, 0)) {
            continue;
        }
        const auto k = static_cast<size_t>(std::lround(pos));
        if (std::abs(r->times[k] - t) > 1e-6 || r->isMissing(k, static_cast<size_t>(m))) {
            continue; // compare at shared instants only
        }
        worst = std::max(worst, (r->at(k, static_cast<size_t>(m)) - raw->at(f, 0)).norm());
        ++compared;
    }
    EXPECT_GT(compared, 10);
    EXPECT_LT(worst, 0.005) << marker;
    // The Kinect knee in the marker world, near the MB knee centre on average.
    const int kneeMb = find("RKJC") >= 0 ? find("RKJC") : find("RKNE");
    ASSERT_GE(kneeMb, 0);
    double sum = 0;
    int n = 0;
    for (size_t k = 0; k < r->frameCount(); ++k) {
        if (!r->isMissing(k, static_cast<size_t>(kneeK)) &&
            !r->isMissing(k, static_cast<size_t>(kneeMb))) {
            sum += (r->at(k, static_cast<size_t>(kneeK)) - r->at(k, static_cast<size_t>(kneeMb)))
                       .norm();
            ++n;
        }
    }
    ASSERT_GT(n, 100);
    EXPECT_LT(sum / n, 0.10);
}

// One damaged file stops `process` (nothing is written) and the message says how to go on
// without it; with --keep-going the exports are written without the failing trial (exit 1
// still).
TEST(CliProcess, ADamagedFileSuggestsKeepGoing) {
    const std::string dir = tempDir("damaged_mini");
    const std::string session = dir + "/mini";
    std::filesystem::copy(kMini, session, std::filesystem::copy_options::recursive);
    std::filesystem::remove_all(session + "/.kinframe-cache");
    {
        std::ofstream bad(session + "/S01/shoulder_flexion/1/mb.tsv", std::ios::trunc);
        bad << "not a recording\n";
    }
    const CliRun stop = runCli("process \"" + session + "\" --out \"" + dir + "/out\" --quiet");
    EXPECT_EQ(stop.code, 1) << stop.output;
    EXPECT_NE(stop.output.find("--keep-going"), std::string::npos) << stop.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out/ranking.csv"));
    const CliRun go =
        runCli("process \"" + session + "\" --out \"" + dir + "/out2\" --quiet --keep-going");
    EXPECT_EQ(go.code, 1) << go.output;
    EXPECT_TRUE(std::filesystem::exists(dir + "/out2/ranking.csv")) << go.output;
}

// LM needs a learned model: --method SEGMENT=LM without one is a usage error, not a run whose
// selected rows silently have no frames.
TEST(CliProcess, LmWithoutALearnedModelIsAUsageError) {
    const std::string out = tempDir("lm_without_model");
    const CliRun r =
        runCli("process \"" + kMini + "\" --out \"" + out + "\" --quiet --method R_leg=LM");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("needs a learned model"), std::string::npos) << r.output;
}

// events auto checks its proposals by preparing the trials as process will; that preparation is
// kept in the prepared-trial cache, so the process after it prepares nothing again.
TEST(CliEvents, AutoLeavesThePreparedTrialsInTheCacheForProcess) {
    const std::string dir = kTemp + "/events_auto_cache";
    const std::string cache = dir + "_cache";
    std::filesystem::remove_all(dir);
    std::filesystem::remove_all(cache);
    ASSERT_EQ(runCli("simulate --subjects 1 --repetitions 2 --movements knee_flexion --seed 3 "
                     "--quiet --out \"" +
                     dir + "\"")
                  .code,
              0);
    const char* before = std::getenv("KINFRAME_CACHE_DIR");
    const std::string saved = before != nullptr ? before : "";
    ::setenv("KINFRAME_CACHE_DIR", cache.c_str(), 1);
    const CliRun events = runCli("events auto \"" + dir + "\"");
    const CliRun process =
        runCli("process \"" + dir + "\" --out \"" + dir + "/out\" --quiet --timing");
    if (before != nullptr) {
        ::setenv("KINFRAME_CACHE_DIR", saved.c_str(), 1);
    } else {
        ::unsetenv("KINFRAME_CACHE_DIR");
    }
    ASSERT_EQ(events.code, 0) << events.output;
    ASSERT_EQ(process.code, 0) << process.output;
    EXPECT_NE(process.output.find(" read, 0 prepared"), std::string::npos) << process.output;
    EXPECT_EQ(process.output.find("cache 0 read"), std::string::npos) << process.output;
}
