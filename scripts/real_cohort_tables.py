#!/usr/bin/env python3
"""The tables of README "A real cohort" from a process run's exports (stats.csv, ranking.csv,
quality.csv): per movement and moving joint, the primary axis's r and RMSE (mean ± SD over
subjects), the geodesic error and the rank of every method; per segment the overall ranking;
per subject the registration RMS, the lags and sync_r. Only the standard library."""
import csv
import statistics
import sys

out, target = sys.argv[1], sys.argv[2]
stats = list(csv.DictReader(open(f"{out}/stats.csv")))
ranking = list(csv.DictReader(open(f"{out}/ranking.csv")))
quality = list(csv.DictReader(open(f"{out}/quality.csv")))
names = {
    "m01": "deep squat", "m02": "hurdle step", "m03": "inline lunge", "m04": "side lunge",
    "m05": "sit to stand", "m06": "standing active straight leg raise",
    "m07": "standing shoulder abduction", "m08": "standing shoulder extension",
    "m09": "standing shoulder internal-external rotation", "m10": "standing shoulder scaption"}
methods = ["TP", "HH", "EB", "SP", "SF", "PM", "PT", "KS"]
child = {"R_hip": "R_thigh", "L_hip": "L_thigh", "R_knee": "R_leg", "L_knee": "L_leg",
         "R_shoulder": "R_arm", "L_shoulder": "L_arm", "R_elbow": "R_forearm",
         "L_elbow": "L_forearm"}


def f(x, d=2):
    return "n/a" if x in ("", None) else f"{float(x):.{d}f}"


def pm(mean, sd, d):
    if mean in ("", None):
        return "n/a"
    return f"{float(mean):.{d}f} ± {float(sd):.{d}f}" if sd not in ("", None) else f(mean, d)


lines = ["# UI-PRMD: the seed's tables on a real cohort", "",
         "Written by `scripts/real_cohort.sh` from `kinframe-cli process` on the session "
         "`kinframe-cli import uiprmd` makes (model `plugin_gait`, segmented, Euler ZXY). "
         "r and RMSE (degrees) on each movement's primary axis, mean ± SD over subjects; geo: "
         "the mean geodesic error of the joint (degrees); rank: the ranking of "
         "README \"Numbers a reviewer accepts\" for that movement (1 = best).", ""]
primary = {}
for r in stats:
    primary.setdefault(r["movement"], set())
movements = sorted({r["movement"] for r in stats})
for mv in movements:
    rows = [r for r in stats if r["movement"] == mv]
    joints = []
    for r in rows:
        if r["joint"] not in joints:
            joints.append(r["joint"])
    # The primary axis: the axis of the ranking's rows (ranking.csv has it per movement).
    axis = {"m07": "eta", "m09": "zeta"}.get(mv, "xi")
    lines += [f"## {mv} {names.get(mv, '')} (primary axis {dict(xi='ξ', eta='η', zeta='ζ')[axis]})", ""]
    lines += ["| method | " + " | ".join(f"{j} r | {j} RMSE | {j} geo | rank" for j in joints) + " |",
              "|---|" + "---|---|---|---|" * len(joints)]
    for m in methods:
        cells = []
        for j in joints:
            row = next((r for r in rows if r["joint"] == j and r["method"] == m and r["axis"] == axis), None)
            rk = next((r for r in ranking if r["movement"] == mv and r["joint"] == j
                       and r["method"] == m and r["segment"] == child[j]), None)
            if row is None:
                cells += ["n/a"] * 4
                continue
            cells += [pm(row["r_mean"], row["r_sd"], 2), pm(row["rmse_mean"], row["rmse_sd"], 1),
                      f(row["geo_mean"], 1), rk["rank"] if rk and rk["rank"] else "n/a"]
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    lines.append("")
lines += ["## Recommendation per segment", "",
          "The overall rows of `ranking.csv` (docs/METHODS.md §8.1): score: the sum, over the "
          "joints the segment's method affects (each segment below at its best) and the rows "
          "where the reference moves, of the mean geodesic error plus the primary-axis RMSE "
          "(degrees); rank: 1 + the methods "
          "whose score is lower by more than 1°; wins: the share of 200 bootstrap resamples of "
          "the subjects in which the method is chosen; r / RMSE / geo: the movement rows' "
          "means. The recommended method is marked ✓ (none where no method agrees).", "",
          "| segment | 1st: score, rank, wins (r / RMSE / geo) | 2nd | 3rd | note |",
          "|---|---|---|---|---|"]
segments = []
for r in ranking:
    if r["movement"] == "" and r["segment"] not in segments:
        segments.append(r["segment"])
for seg in segments:
    rows = [r for r in ranking if r["segment"] == seg and r["movement"] == "" and r["score_deg"]]
    rows.sort(key=lambda r: float(r["score_deg"]))
    if not rows:
        kept = next(r for r in ranking if r["segment"] == seg and r["movement"] == "")
        lines.append(f"| {seg} | {kept['method']} (kept) | | | {kept['note']} |")
        continue
    cells = [f"{'✓ ' if r['recommended'] == 'yes' else ''}{r['method']}: {f(r['score_deg'], 1)}, "
             f"{r['rank']}, {f(r['bootstrap_wins'], 2)} "
             f"({f(r['r_mean'])} / {f(r['rmse_mean'], 1)} / {f(r['geo_mean'], 1)})" for r in rows[:3]]
    note = next((r["note"] for r in rows if r["note"].startswith("no method agrees")), "")
    lines.append(f"| {seg} | " + " | ".join(cells + [""] * (3 - len(cells))) + f" | {note} |")
lines += ["", "## Registration and synchronisation per subject", "",
          "registration: RMS (mm) of the Kinect joints against the Plug-in Gait joint centres "
          "after a rigid fit over each repetition (median over the subject's repetitions); lag: "
          "t_kinect − t_mb found per repetition (median, range); sync?: repetitions with sync_r "
          "below 0.8.", "",
          "| subject | repetitions | registration RMS (mm) | lag (s) | sync_r median | sync? |",
          "|---|---|---|---|---|---|"]
for s in sorted({q["subject"] for q in quality}):
    qs = [q for q in quality if q["subject"] == s]
    reg = [float(q["registration_rms_mm"]) for q in qs if q["registration_rms_mm"]]
    lag = [float(q["kinect_lag_s"]) for q in qs]
    sr = [float(q["sync_r"]) for q in qs if q["sync_r"]]
    lines.append(f"| {s} | {len(qs)} | {statistics.median(reg):.0f} | {statistics.median(lag):+.2f} "
                 f"({min(lag):+.2f} … {max(lag):+.2f}) | {statistics.median(sr):.3f} | "
                 f"{sum(1 for x in sr if x < 0.8)} |")
open(target, "w").write("\n".join(lines) + "\n")

# The README's summary: per movement, the right side's moving joints on the primary axis, TP
# (the method `selected` by default) and the method with the lowest mean RMSE.
summary = ["| movement | joint | TP r | TP RMSE | TP geo | lowest RMSE | its r | its RMSE | its geo |",
           "|---|---|---|---|---|---|---|---|---|"]
for mv in movements:
    axis = {"m07": "eta", "m09": "zeta"}.get(mv, "xi")
    for j in (["R_shoulder", "R_elbow"] if mv >= "m07" else ["R_hip", "R_knee"]):
        rows = [r for r in stats if r["movement"] == mv and r["joint"] == j and r["axis"] == axis
                and r["method"] in methods]
        tp = next((r for r in rows if r["method"] == "TP"), None)
        ok = [r for r in rows if r["rmse_mean"]]
        best = min(ok, key=lambda r: float(r["rmse_mean"])) if ok else None
        cell = lambda r, k, d: f(r[k], d) if r else "n/a"
        summary.append(f"| {mv} {names[mv]} | {j} | {cell(tp, 'r_mean', 2)} | {cell(tp, 'rmse_mean', 1)} | "
                       f"{cell(tp, 'geo_mean', 1)} | {best['method'] if best else 'n/a'} | "
                       f"{cell(best, 'r_mean', 2)} | {cell(best, 'rmse_mean', 1)} | {cell(best, 'geo_mean', 1)} |")
print("\n".join(summary))
