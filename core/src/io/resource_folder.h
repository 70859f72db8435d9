#pragma once
// Data files of a resources folder (resources/skeletons, resources/angles): every *.json of it,
// in name order, read once by a loader; the first file that fails is the error.

#include "kinframe/util/result.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

namespace kinframe::io::detail {

/// One data file: parsed as JSON and built into an item by build(json, path); a file that
/// cannot be opened or read is an error naming it ("not a valid WHAT: …").
template <class Build>
auto loadJsonFile(const std::string& path, const std::string& what, const Build& build)
    -> decltype(build(nlohmann::json(), path)) {
    std::ifstream f(path, std::ios::binary);
    if (!f) {
        return makeError("cannot open file", path);
    }
    try {
        return build(nlohmann::json::parse(f), path);
    } catch (const nlohmann::json::exception& e) {
        return makeError("not a valid " + what + ": " + e.what(), path);
    }
}

template <class T, class Load>
Result<std::vector<T>> loadResourceFolder(const std::string& dir, const Load& load) {
    std::vector<std::string> files;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
        if (e.path().extension() == ".json") {
            files.push_back(e.path().string());
        }
    }
    if (ec || files.empty()) {
        return makeError("no data files (*.json) in the resources folder", dir);
    }
    std::sort(files.begin(), files.end());
    std::vector<T> all;
    for (const std::string& p : files) {
        auto item = load(p);
        if (!item) {
            return item.error();
        }
        all.push_back(std::move(*item));
    }
    return all;
}

/// The folder's items, loaded on the first call (thread-safe) and kept.
template <class T, class Load>
Result<const std::vector<T>*> getResourceFolder(const std::string& dir, const Load& load) {
    static std::once_flag once;
    static std::vector<T> items;
    static Error failure;
    static bool failed = false;
    std::call_once(once, [&] {
        auto r = loadResourceFolder<T>(dir, load);
        if (r) {
            items = std::move(*r);
        } else {
            failure = r.error();
            failed = true;
        }
    });
    if (failed) {
        return failure;
    }
    return &items;
}

} // namespace kinframe::io::detail
