// A CSV of named joint columns from any recorder (FORMATS: "Joint CSV"): the Azure Kinect CSV
// (PyMoCapViewer: `PELVIS (c);PELVIS (x);…`, mm, a `timestamp` in µs, an orientations partner
// with `(w)` columns), the MediaPipe Pose CSV (`frame,time_s,NOSE_x,…,NOSE_visibility`), and
// `SpineBase.x` / `SpineBase_X` / `PELVIS (x)` columns with an optional state, inferred or
// confidence column per joint; `,` or `;`; a time column in s, ms, µs or clock time.

#include "kinframe/io/recording.h"

#include "kinframe/io/text.h"
#include "kinframe/util/files.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

namespace kinframe::io {

namespace {

std::string lower(std::string_view s) {
    std::string o(s);
    for (char& c : o) {
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    return o;
}

std::string_view unquote(std::string_view s) {
    s = trim(s);
    if (s.size() >= 2 && s.front() == '"' && s.back() == '"') {
        s = s.substr(1, s.size() - 2);
    }
    return trim(s);
}

enum class Comp { X, Y, Z, W, Level, Probability, State };

std::optional<Comp> parseComp(const std::string& c) {
    if (c == "x") {
        return Comp::X;
    }
    if (c == "y") {
        return Comp::Y;
    }
    if (c == "z") {
        return Comp::Z;
    }
    if (c == "w") {
        return Comp::W;
    }
    if (c == "c") {
        return Comp::Level; // the Azure SDK's confidence level, 0 to 3
    }
    if (c == "visibility" || c == "confidence" || c == "likelihood" || c == "presence" ||
        c == "score" || c == "conf") {
        return Comp::Probability;
    }
    if (c == "state" || c == "trackingstate" || c == "tracking_state" || c == "inferred" ||
        c == "status") {
        return Comp::State;
    }
    return std::nullopt;
}

// "PELVIS (x)", "SpineBase.x", "SpineBase_X", "NOSE_visibility", "Head x": joint and component.
std::optional<std::pair<std::string, Comp>> splitJointColumn(std::string_view h) {
    if (h.size() > 4 && h.back() == ')') {
        const auto open = h.rfind('(');
        if (open != std::string_view::npos && open > 0) {
            const auto c = parseComp(lower(trim(h.substr(open + 1, h.size() - open - 2))));
            const std::string_view name = trim(h.substr(0, open));
            if (c && !name.empty()) {
                return std::make_pair(std::string(name), *c);
            }
        }
        return std::nullopt;
    }
    const auto sep = h.find_last_of("_. ");
    if (sep == std::string_view::npos || sep == 0 || sep + 1 >= h.size()) {
        return std::nullopt;
    }
    std::string suffix = lower(h.substr(sep + 1));
    std::string_view name = h.substr(0, sep);
    // "tracking_state": the separator is inside the component's own name.
    if (suffix == "state" && name.size() > 9 &&
        lower(name.substr(name.size() - 9)) == "_tracking") {
        name = name.substr(0, name.size() - 9);
    }
    const auto c = parseComp(suffix);
    if (!c) {
        return std::nullopt;
    }
    return std::make_pair(std::string(trim(name)), *c);
}

enum class TimeUnit { Unknown, Seconds, Milliseconds, Microseconds, Clock };

std::optional<TimeUnit> timeColumn(const std::string& h) {
    static const std::map<std::string, TimeUnit> names = {
        {"time", TimeUnit::Unknown},
        {"timestamp", TimeUnit::Unknown},
        {"t", TimeUnit::Seconds},
        {"time_s", TimeUnit::Seconds},
        {"time (s)", TimeUnit::Seconds},
        {"time_sec", TimeUnit::Seconds},
        {"seconds", TimeUnit::Seconds},
        {"timestamp_s", TimeUnit::Seconds},
        {"time_ms", TimeUnit::Milliseconds},
        {"time (ms)", TimeUnit::Milliseconds},
        {"timestamp_ms", TimeUnit::Milliseconds},
        {"time_us", TimeUnit::Microseconds},
        {"time (us)", TimeUnit::Microseconds},
        {"time (\xC2\xB5s)", TimeUnit::Microseconds},
        {"time_\xC2\xB5s", TimeUnit::Microseconds},
        {"timestamp_us", TimeUnit::Microseconds},
        {"clock", TimeUnit::Clock},
        {"clock_time", TimeUnit::Clock},
        {"datetime", TimeUnit::Clock},
        {"time_of_day", TimeUnit::Clock},
    };
    const auto it = names.find(h);
    if (it == names.end()) {
        return std::nullopt;
    }
    return it->second;
}

bool isFrameColumn(const std::string& h) {
    return h == "frame" || h == "frame#" || h == "frame_idx" || h == "frame_index" ||
           h == "frame_number" || h == "index";
}

bool isBodyColumn(const std::string& h) {
    return h == "body_idx" || h == "body" || h == "body_id" || h == "bodyid" || h == "person" ||
           h == "person_id" || h == "tracking_id";
}

// "12:34:56", "12:34:56.789", "2026-01-01 12:34:56.5", "2026-01-01T12:34:56": seconds of the
// day, or nullopt.
std::optional<double> parseClock(std::string_view f) {
    f = unquote(f);
    if (const auto sp = f.find_last_of(" T"); sp != std::string_view::npos) {
        f = f.substr(sp + 1);
    }
    double parts[3] = {0, 0, 0};
    int n = 0;
    while (n < 3) {
        const auto colon = f.find(':');
        const std::string_view p = colon == std::string_view::npos ? f : f.substr(0, colon);
        if (!parseDouble(p, parts[n]) || !std::isfinite(parts[n]) || parts[n] < 0) {
            return std::nullopt;
        }
        ++n;
        if (colon == std::string_view::npos) {
            break;
        }
        f = f.substr(colon + 1);
    }
    if (n != 3) {
        return std::nullopt;
    }
    return parts[0] * 3600 + parts[1] * 60 + parts[2];
}

struct Layout {
    char sep = ',';
    int timeCol = -1;
    TimeUnit unit = TimeUnit::Unknown;
    int frameCol = -1;
    int bodyCol = -1;
    std::vector<std::string> joints;
    // Per joint: the columns of x, y, z, w and of a state-like column (−1 where absent).
    std::vector<std::array<int, 4>> xyzw;
    std::vector<int> state;
    std::vector<Comp> stateKind;
    size_t columns = 0;
    /// Names with some but not all of x, y, z (a recorder's Lean_X, Lean_Y): no joint, left out.
    std::vector<std::string> ignored;
    std::vector<std::string> unused; // columns of no joint, time, frame or body
};

char pickSeparator(std::string_view header) {
    const auto semis = std::count(header.begin(), header.end(), ';');
    const auto commas = std::count(header.begin(), header.end(), ',');
    return semis > commas ? ';' : ',';
}

Result<Layout> readLayout(std::string_view header, const LineReader& in) {
    Layout L;
    L.sep = pickSeparator(header);
    std::vector<std::string_view> f;
    splitFields(header, L.sep, f);
    while (!f.empty() && trim(f.back()).empty()) {
        f.pop_back(); // a trailing separator
    }
    L.columns = f.size();
    std::map<std::string, size_t> index;
    for (size_t i = 0; i < f.size(); ++i) {
        const std::string_view h = unquote(f[i]);
        const std::string lh = lower(h);
        const int col = static_cast<int>(i);
        if (const auto u = timeColumn(lh); u && L.timeCol < 0) {
            L.timeCol = col;
            L.unit = *u;
            continue;
        }
        if (isFrameColumn(lh) && L.frameCol < 0) {
            L.frameCol = col;
            continue;
        }
        if (isBodyColumn(lh) && L.bodyCol < 0) {
            L.bodyCol = col;
            continue;
        }
        const auto jc = splitJointColumn(h);
        if (!jc) {
            if (!h.empty()) {
                L.unused.emplace_back(h); // a column KinFrame does not use
            }
            continue;
        }
        auto [it, added] = index.emplace(jc->first, L.joints.size());
        if (added) {
            L.joints.push_back(jc->first);
            L.xyzw.push_back({-1, -1, -1, -1});
            L.state.push_back(-1);
            L.stateKind.push_back(Comp::State);
        }
        const size_t j = it->second;
        const Comp c = jc->second;
        int* slot = c == Comp::X   ? &L.xyzw[j][0]
                    : c == Comp::Y ? &L.xyzw[j][1]
                    : c == Comp::Z ? &L.xyzw[j][2]
                    : c == Comp::W ? &L.xyzw[j][3]
                                   : &L.state[j];
        if (*slot >= 0) {
            return in.makeErrorAt(columnOf(header, f, i), "one column per joint component",
                                  "a second " + quote(h));
        }
        *slot = col;
        if (c == Comp::Level || c == Comp::Probability || c == Comp::State) {
            L.stateKind[j] = c;
        }
    }
    // A name with some of x, y and z but not all three is no joint (the Kinect Data Collection
    // Tool's Lean_X, Lean_Y beside its 25 joints): left out and named, not the whole file refused.
    std::string firstIncomplete;
    for (size_t j = L.joints.size(); j-- > 0;) {
        if (L.xyzw[j][0] < 0 || L.xyzw[j][1] < 0 || L.xyzw[j][2] < 0) {
            firstIncomplete = L.joints[j];
            L.ignored.insert(L.ignored.begin(), L.joints[j]);
            L.joints.erase(L.joints.begin() + static_cast<long>(j));
            L.xyzw.erase(L.xyzw.begin() + static_cast<long>(j));
            L.state.erase(L.state.begin() + static_cast<long>(j));
            L.stateKind.erase(L.stateKind.begin() + static_cast<long>(j));
        }
    }
    if (L.joints.empty() && !firstIncomplete.empty()) {
        return in.makeErrorAt(1, "x, y and z columns for joint " + quote(firstIncomplete),
                              "only some of them");
    }
    if (L.joints.size() < 3) {
        return in.makeErrorAt(1,
                              "named joint columns (NAME_x, NAME.x or NAME (x)) of 3 joints "
                              "or more",
                              std::to_string(L.joints.size()) +
                                  (firstIncomplete.empty() ? std::string()
                                                           : " (and " + quote(firstIncomplete) +
                                                                 " with only some of x, y and z)"));
    }
    return L;
}

// A state-like cell as a Kinect tracking state: 2 tracked, 1 inferred (low confidence), 0 not.
int toState(Comp kind, std::string_view cell, double v, bool number) {
    if (!number) {
        const std::string t = lower(unquote(cell));
        if (t == "tracked" || t == "high" || t == "medium") {
            return 2;
        }
        if (t == "inferred" || t == "low") {
            return 1;
        }
        return 0;
    }
    switch (kind) {
    case Comp::Level:
        return v >= 2 ? 2 : (v >= 1 ? 1 : 0);
    case Comp::Probability:
        return v >= 0.5 ? 2 : (v > 0 ? 1 : 0);
    default: // 0 not tracked, 1 inferred, 2 tracked (the Kinect SDK's TrackingState)
        return v >= 2 ? 2 : (v >= 1 ? 1 : 0);
    }
}

struct Table {
    Layout layout;
    std::vector<double> rawTimes;
    std::vector<int> lines;
    std::vector<double> values; // rows × joints × 4 (x y z w)
    std::vector<int> states;    // rows × joints
    size_t droppedOtherBodies = 0;
    int firstFrame = 1;
};

Result<Table> readTable(LineReader& in) {
    std::string_view line;
    if (!in.next(line)) {
        return makeError("an empty file: expected a header row of named joint columns", in.name());
    }
    const std::string header(line);
    auto layout = readLayout(header, in);
    if (!layout) {
        return layout.error();
    }
    Table t;
    t.layout = std::move(*layout);
    const Layout& L = t.layout;
    const size_t J = L.joints.size();
    std::vector<std::string_view> f;
    std::optional<double> body;
    while (in.next(line)) {
        if (trim(line).empty()) {
            continue;
        }
        splitFields(line, L.sep, f);
        while (f.size() > L.columns && trim(f.back()).empty()) {
            f.pop_back();
        }
        if (f.size() != L.columns) {
            return in.makeErrorAt(1, std::to_string(L.columns) + " fields as in the header",
                                  std::to_string(f.size()));
        }
        auto number = [&](int col, double& v, const char* what = "a number") -> Status {
            const std::string_view cell = unquote(f[static_cast<size_t>(col)]);
            if (cell.empty() || lower(cell) == "nan") {
                v = NAN;
                return Ok{};
            }
            if (!parseDouble(cell, v) || !std::isfinite(v)) {
                return in.makeErrorAt(columnOf(line, f, static_cast<size_t>(col)), what,
                                      quote(cell));
            }
            return Ok{};
        };
        if (L.bodyCol >= 0) {
            double b = 0;
            if (auto st = number(L.bodyCol, b); !st) {
                return st.error();
            }
            if (!body) {
                body = b;
            } else if (b != *body) {
                ++t.droppedOtherBodies;
                continue;
            }
        }
        double time = NAN;
        if (L.timeCol >= 0) {
            const std::string_view cell = unquote(f[static_cast<size_t>(L.timeCol)]);
            const bool clock = L.unit == TimeUnit::Clock ||
                               (L.unit == TimeUnit::Unknown && cell.find(':') != cell.npos);
            if (clock) {
                const auto c = parseClock(cell);
                if (!c) {
                    return in.makeErrorAt(columnOf(line, f, static_cast<size_t>(L.timeCol)),
                                          "a clock time hh:mm:ss[.fff]", quote(cell));
                }
                time = *c;
                t.layout.unit = TimeUnit::Clock;
            } else {
                if (auto st = number(L.timeCol, time); !st) {
                    return st.error();
                }
                if (!std::isfinite(time)) {
                    return in.makeErrorAt(columnOf(line, f, static_cast<size_t>(L.timeCol)),
                                          "a time", "an empty cell");
                }
            }
        }
        if (L.frameCol >= 0 && t.rawTimes.empty()) {
            double fr = 1;
            if (auto st = number(L.frameCol, fr); st && std::isfinite(fr) && std::abs(fr) < 1e9) {
                t.firstFrame = static_cast<int>(fr);
            }
        }
        for (size_t j = 0; j < J; ++j) {
            double v[4] = {NAN, NAN, NAN, NAN};
            for (size_t c = 0; c < 4; ++c) {
                if (L.xyzw[j][c] >= 0) {
                    if (auto st = number(L.xyzw[j][c], v[c], "a coordinate (a number)"); !st) {
                        return st.error();
                    }
                }
            }
            int state = 2;
            if (L.state[j] >= 0) {
                const std::string_view cell = unquote(f[static_cast<size_t>(L.state[j])]);
                double s = 0;
                const bool isNumber = parseDouble(cell, s) && std::isfinite(s);
                state = cell.empty() ? 0 : toState(L.stateKind[j], cell, s, isNumber);
            }
            t.values.insert(t.values.end(), v, v + 4);
            t.states.push_back(state);
        }
        t.rawTimes.push_back(time);
        t.lines.push_back(in.lineNumber());
    }
    if (t.rawTimes.empty()) {
        return makeError("a header but no data rows", in.name());
    }
    return t;
}

// Seconds from the time column (s, ms, µs or clock), or frame / 30 Hz without one.
void setTimes(const Table& t, Recording& r) {
    const size_t n = t.rawTimes.size();
    r.times.resize(n);
    if (t.layout.timeCol < 0) {
        r.rateHz = 30.0;
        r.nominalTimes = true;
        for (size_t k = 0; k < n; ++k) {
            r.times[k] = static_cast<double>(k) / r.rateHz;
        }
        return;
    }
    TimeUnit unit = t.layout.unit;
    std::vector<double> steps;
    for (size_t k = 1; k < n; ++k) {
        if (t.rawTimes[k] > t.rawTimes[k - 1]) {
            steps.push_back(t.rawTimes[k] - t.rawTimes[k - 1]);
        }
    }
    std::sort(steps.begin(), steps.end());
    const double median = steps.empty() ? 0.0 : steps[steps.size() / 2];
    if (unit == TimeUnit::Unknown) {
        // Frame steps of 1 to 1000 ms: the step's size says the unit.
        unit = median >= 1000.0 ? TimeUnit::Microseconds
               : median >= 1.0  ? TimeUnit::Milliseconds
                                : TimeUnit::Seconds;
        r.warnings.push_back(std::string("time column without a unit: read as ") +
                             (unit == TimeUnit::Microseconds   ? "µs"
                              : unit == TimeUnit::Milliseconds ? "ms"
                                                               : "s") +
                             " from its step");
    }
    const double scale = unit == TimeUnit::Microseconds   ? 1e-6
                         : unit == TimeUnit::Milliseconds ? 1e-3
                                                          : 1.0;
    // Clock times of 1 s resolution repeat over many rows: spread by the rows per second.
    size_t repeats = 0;
    for (size_t k = 1; k < n; ++k) {
        repeats += t.rawTimes[k] == t.rawTimes[k - 1] ? 1 : 0;
    }
    if (unit == TimeUnit::Clock && n > 2 && 2 * repeats > n) {
        std::vector<size_t> perSecond;
        size_t run = 1;
        for (size_t k = 1; k < n; ++k) {
            if (t.rawTimes[k] == t.rawTimes[k - 1]) {
                ++run;
            } else {
                perSecond.push_back(run);
                run = 1;
            }
        }
        // The first and last seconds are partial; the others hold the nominal rate's rows.
        std::vector<size_t> whole(perSecond.size() > 2 ? perSecond.begin() + 1 : perSecond.begin(),
                                  perSecond.end());
        if (whole.empty()) {
            whole.push_back(run);
        }
        std::sort(whole.begin(), whole.end());
        const double hz = static_cast<double>(whole[whole.size() / 2]);
        r.rateHz = hz;
        const size_t firstRun = perSecond.empty() ? run : perSecond.front();
        // The first row sits firstRun rows before the next whole second.
        const double start = t.rawTimes[0] + 1.0 - static_cast<double>(firstRun) / hz;
        for (size_t k = 0; k < n; ++k) {
            r.times[k] = start + static_cast<double>(k) / hz;
        }
        r.warnings.push_back("clock times of 1 s resolution: rows spread at " +
                             std::to_string(static_cast<int>(hz)) +
                             " Hz (the median rows per second)");
        return;
    }
    for (size_t k = 0; k < n; ++k) {
        r.times[k] = t.rawTimes[k] * scale;
    }
    r.rateHz = median > 0 ? 1.0 / (median * scale) : 30.0;
}

// Millimetres when the coordinates are large for metres (a median |value| over 10).
double unitScale(const std::vector<double>& values) {
    std::vector<double> a;
    for (size_t i = 0; i < values.size(); i += 4) {
        for (size_t c = 0; c < 3; ++c) {
            if (std::isfinite(values[i + c]) && values[i + c] != 0.0) {
                a.push_back(std::abs(values[i + c]));
            }
        }
        if (a.size() > 4096) {
            break;
        }
    }
    if (a.empty()) {
        return 1.0;
    }
    std::nth_element(a.begin(), a.begin() + static_cast<long>(a.size() / 2), a.end());
    return a[a.size() / 2] > 10.0 ? 1e-3 : 1.0;
}

Result<Recording> parseTable(LineReader& in, LineReader* orient) {
    auto t = readTable(in);
    if (!t) {
        return t.error();
    }
    const Layout& L = t->layout;
    const size_t J = L.joints.size();
    const size_t n = t->rawTimes.size();
    bool quaternions = true;
    for (const auto& c : L.xyzw) {
        quaternions = quaternions && c[3] >= 0;
    }
    if (quaternions) {
        return makeError("a file of joint orientations (w x y z columns) without positions: "
                         "KinFrame reads it with its positions file (…positions… beside "
                         "…orientations…)",
                         in.name());
    }
    Recording r;
    r.format = "joint-csv";
    r.file = in.name();
    r.labels = L.joints;
    if (!L.ignored.empty()) {
        std::string names;
        for (const std::string& n : L.ignored) {
            names += (names.empty() ? "" : ", ") + n;
        }
        r.trackerNotes.push_back("columns of no joint (not x, y and z) ignored: " + names);
    }
    if (!L.unused.empty()) {
        std::string names;
        for (size_t i = 0; i < L.unused.size() && i < 12; ++i) {
            names += (i > 0 ? ", " : "") + L.unused[i];
        }
        if (L.unused.size() > 12) {
            names += ", … (" + std::to_string(L.unused.size()) + " in all)";
        }
        r.trackerNotes.push_back("columns not used: " + names);
    }
    r.firstFrame = t->firstFrame;
    r.firstDataLine = t->lines.front();
    setTimes(*t, r);
    const double scale = unitScale(t->values);
    r.samples.resize(n * J);
    r.missing.resize(n * J);
    bool anyState = false;
    for (int s : L.state) {
        anyState = anyState || s >= 0;
    }
    if (anyState) {
        r.states = t->states;
    }
    for (size_t i = 0; i < n * J; ++i) {
        const double* v = &t->values[4 * i];
        const bool zero = v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0; // undetected (OpenPose)
        const bool finite = std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
        r.missing[i] = finite && !zero ? 0 : 1;
        r.samples[i] =
            r.missing[i] ? Vec3(Vec3::Constant(NAN)) : Vec3(Vec3(v[0], v[1], v[2]) * scale);
        if (anyState && r.missing[i]) {
            r.states[i] = 0;
        }
    }
    if (t->droppedOtherBodies > 0) {
        r.warnings.push_back("rows of other bodies dropped: " +
                             std::to_string(t->droppedOtherBodies) + " (the first body kept)");
    }
    if (orient != nullptr) {
        auto o = readTable(*orient);
        if (!o) {
            return o.error();
        }
        if (o->rawTimes.size() != n) {
            return makeError("an orientations file of " + std::to_string(o->rawTimes.size()) +
                                 " rows for a positions file of " + std::to_string(n),
                             orient->name());
        }
        r.orientations.assign(n * J, Eigen::Vector4d::Constant(NAN));
        for (size_t oj = 0; oj < o->layout.joints.size(); ++oj) {
            const auto it = std::find(L.joints.begin(), L.joints.end(), o->layout.joints[oj]);
            if (it == L.joints.end() || o->layout.xyzw[oj][3] < 0) {
                continue;
            }
            const auto j = static_cast<size_t>(it - L.joints.begin());
            for (size_t k = 0; k < n; ++k) {
                if (o->rawTimes[k] != t->rawTimes[k] && std::isfinite(t->rawTimes[k])) {
                    return makeError("the orientations file's row " + std::to_string(k + 1) +
                                         " has another time than the positions file's",
                                     orient->name());
                }
                const double* v = &o->values[4 * (k * o->layout.joints.size() + oj)];
                const Eigen::Vector4d q(v[3], v[0], v[1], v[2]); // stored w first
                if (q.allFinite() && q.norm() > 0.5 && q.norm() < 1.5) {
                    r.orientations[k * J + j] = q.normalized();
                }
            }
        }
    }
    auto st = dropWildTimestamps(r, t->lines);
    if (!st) {
        return st.error();
    }
    return r;
}

std::string orientationsPartner(const std::string& path) {
    const std::filesystem::path p(path);
    std::string name = p.filename().string();
    const auto at = name.find("positions");
    if (at == std::string::npos) {
        return "";
    }
    name.replace(at, 9, "orientations");
    const auto partner = p.parent_path() / name;
    return std::filesystem::is_regular_file(partner) ? partner.string() : "";
}

} // namespace

bool sniffJointCsv(std::string_view firstRow) {
    if (firstRow.empty() || std::isdigit(static_cast<unsigned char>(firstRow.front())) ||
        firstRow.front() == '-') {
        return false;
    }
    std::vector<std::string_view> f;
    splitFields(firstRow, pickSeparator(firstRow), f);
    std::map<std::string, int> seen;
    for (auto h : f) {
        if (const auto jc = splitJointColumn(unquote(h));
            jc && (jc->second == Comp::X || jc->second == Comp::Y || jc->second == Comp::Z)) {
            ++seen[jc->first];
        }
    }
    const auto joints =
        std::count_if(seen.begin(), seen.end(), [](const auto& e) { return e.second == 3; });
    return joints >= 3;
}

Result<Recording> parseJointCsv(std::string_view text, const std::string& name,
                                std::string_view orientations,
                                const std::string& orientationsName) {
    LineReader in = LineReader::fromMemory(text, name);
    if (orientations.empty()) {
        return finishRead(parseTable(in, nullptr));
    }
    LineReader o =
        LineReader::fromMemory(orientations, orientationsName.empty() ? name : orientationsName);
    return finishRead(parseTable(in, &o));
}

Result<Recording> readJointCsv(const std::string& path) {
    std::string positions = path;
    std::string orient = orientationsPartner(path);
    if (orient.empty() && path.find("orientations") != std::string::npos) {
        // The orientations file given: read its positions partner with it.
        const std::filesystem::path p(path);
        std::string name = p.filename().string();
        name.replace(name.find("orientations"), 12, "positions");
        const auto partner = (p.parent_path() / name).string();
        if (std::filesystem::is_regular_file(partner)) {
            positions = partner;
            orient = path;
        }
    }
    auto in = LineReader::open(positions);
    if (!in) {
        return in.error();
    }
    if (orient.empty()) {
        return finishRead(parseTable(*in, nullptr));
    }
    auto o = LineReader::open(orient);
    if (!o) {
        return o.error();
    }
    auto r = finishRead(parseTable(*in, &*o));
    if (!r && positions != path && r.error().file != path) {
        // The orientations file was given: say which file of the pair is at fault.
        Error e = r.error();
        if (e.message.empty()) {
            e.expected += " (the positions partner of " + path + ")";
        } else {
            e.message += " (the positions partner of " + path + ")";
        }
        return e;
    }
    return r;
}

Status writeAzureKinectCsv(const Recording& r, const std::string& positionsPath,
                           const std::string& orientationsPath) {
    std::string pos = "timestamp;body_idx";
    std::string ori = pos;
    for (const std::string& l : r.labels) {
        pos += ";" + l + " (c);" + l + " (x);" + l + " (y);" + l + " (z)";
        ori += ";" + l + " (w);" + l + " (x);" + l + " (y);" + l + " (z)";
    }
    pos += "\r\n";
    ori += "\r\n";
    char buf[160];
    for (size_t k = 0; k < r.frameCount(); ++k) {
        std::snprintf(buf, sizeof buf, "%lld;1", std::llround(r.times[k] * 1e6));
        pos += buf;
        ori += buf;
        for (size_t j = 0; j < r.labelCount(); ++j) {
            const Vec3& p = r.at(k, j);
            if (r.isMissing(k, j) || !p.allFinite()) {
                pos += ";0;0.000000;0.000000;0.000000";
            } else {
                std::snprintf(buf, sizeof buf, ";2;%.6f;%.6f;%.6f", p.x() * 1e3, p.y() * 1e3,
                              p.z() * 1e3);
                pos += buf;
            }
            const Eigen::Vector4d q = r.hasOrientations() ? r.orientations[k * r.labelCount() + j]
                                                          : Eigen::Vector4d(1, 0, 0, 0);
            if (q.allFinite()) {
                std::snprintf(buf, sizeof buf, ";%.6f;%.6f;%.6f;%.6f", q[0], q[1], q[2], q[3]);
                ori += buf;
            } else {
                ori += ";1.000000;0.000000;0.000000;0.000000";
            }
        }
        pos += "\r\n";
        ori += "\r\n";
    }
    if (auto st = util::writeFileAtomically(positionsPath, pos); !st) {
        return st;
    }
    return util::writeFileAtomically(orientationsPath, ori);
}

Status writeMediaPipeCsv(const Recording& r, const std::string& path) {
    std::string out = "frame,time_s";
    for (const std::string& l : r.labels) {
        out += "," + l + "_x," + l + "_y," + l + "_z," + l + "_visibility";
    }
    out += "\n";
    char buf[160];
    for (size_t k = 0; k < r.frameCount(); ++k) {
        std::snprintf(buf, sizeof buf, "%zu,%.6f", k, r.times[k]);
        out += buf;
        for (size_t j = 0; j < r.labelCount(); ++j) {
            const Vec3& p = r.at(k, j);
            if (r.isMissing(k, j) || !p.allFinite()) {
                out += ",,,,0.0";
            } else {
                std::snprintf(buf, sizeof buf, ",%.6f,%.6f,%.6f,0.99", p.x(), p.y(), p.z());
                out += buf;
            }
        }
        out += "\n";
    }
    return util::writeFileAtomically(path, out);
}

} // namespace kinframe::io
