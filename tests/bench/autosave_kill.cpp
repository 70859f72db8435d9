// kill -9 during autosave, many times: a child process saves kinframe.json over and over
// (each save a different state), the parent kills it with SIGKILL at a random moment, then
// checks that the file is whole and byte for byte one of the saved states. Prints the count.
//
//   autosave_kill DIR [ROUNDS]     (default 1000 rounds)

#include "kinframe/io/session.h"
#include "kinframe/util/files.h"

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

using namespace kinframe;
namespace fs = std::filesystem;

namespace {

constexpr int kStates = 64;

// State i: i + 1 trials with events, each a little different (and the file larger).
io::Edits makeState(int i) {
    io::Edits e;
    for (int k = 0; k <= i; ++k) {
        e.events["S01/knee_flexion/" + std::to_string(k + 1)] = {
            EventPair{0.5 + 0.01 * k + 0.001 * i, 4.0 + 0.01 * k}, EventPair{1.0, 5.0},
            std::nullopt, k % 2 == 0 ? "manual" : "auto"};
    }
    e.methods["thigh"].method = static_cast<Method>(i % 7);
    return e;
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: autosave_kill DIR [ROUNDS]\n");
        return 2;
    }
    const std::string dir = argv[1];
    const int rounds = argc > 2 ? std::atoi(argv[2]) : 1000;
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string path = dir + "/kinframe.json";
    // The exact bytes of every state, as a save writes them.
    std::map<std::string, int> states;
    for (int i = 0; i < kStates; ++i) {
        const std::string probe = dir + "/state.json";
        if (!io::saveEdits(makeState(i), probe).ok()) {
            std::fprintf(stderr, "autosave_kill: cannot write %s\n", probe.c_str());
            return 1;
        }
        states[*util::readWholeFile(probe)] = i;
    }
    fs::remove(dir + "/state.json");
    if (!io::saveEdits(makeState(0), path).ok()) {
        return 1;
    }
    std::mt19937 rng(12345);
    std::uniform_int_distribution<int> delayUs(200, 20000);
    int whole = 0;
    int leftovers = 0;
    std::map<int, int> seen;
    for (int round = 0; round < rounds; ++round) {
        const pid_t pid = fork();
        if (pid < 0) {
            std::perror("fork");
            return 1;
        }
        if (pid == 0) {
            for (int i = round % kStates;; i = (i + 1) % kStates) {
                (void)io::saveEdits(makeState(i), path);
            }
        }
        usleep(static_cast<useconds_t>(delayUs(rng)));
        kill(pid, SIGKILL);
        int status = 0;
        waitpid(pid, &status, 0);
        const auto text = util::readWholeFile(path);
        const auto it = text ? states.find(*text) : states.end();
        if (it != states.end()) {
            ++whole;
            ++seen[it->second];
        } else {
            std::fprintf(stderr, "round %d: %s is not one of the saved states (%zu bytes)\n", round,
                         path.c_str(), text ? text->size() : 0);
        }
        // A killed writer may leave its temporary file; it never replaces kinframe.json.
        for (const auto& f : fs::directory_iterator(dir)) {
            if (f.path().filename().string().rfind("kinframe.json.tmp-", 0) == 0) {
                fs::remove(f.path());
                ++leftovers;
            }
        }
    }
    std::printf("autosave kill -9: %d of %d rounds left kinframe.json whole and equal to a saved "
                "state (%zu distinct states seen); %d temporary files of killed writers "
                "removed\n",
                whole, rounds, seen.size(), leftovers);
    return whole == rounds ? 0 : 1;
}
