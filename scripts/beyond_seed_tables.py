#!/usr/bin/python3
"""docs/beyond_the_seed.md from the cross-validation records of kinframe-cli train's models."""
import json
import sys


def fmt(v, digits):
    return "n/a" if v is None else f"{v:.{digits}f}"


def method_table(methods, lines):
    lines.append("| method | mean r | median RMSE (°) | median geo (°) | rows |")
    lines.append("|---|---|---|---|---|")
    for m in methods:
        lines.append(f"| {m['method']} | {fmt(m['mean_r'], 3)} | {fmt(m['median_rmse'], 1)} | "
                     f"{fmt(m['median_geo'], 1)} | {m['rows']} |")


NONE = {"mean_r": None, "median_rmse": None, "median_geo": None, "rows": 0}


def by_name(methods, name):
    return next((m for m in methods if m["method"] == name), NONE)


def goal_line(cv, lines):
    o = cv["overall"]
    best = by_name(o["methods"], o["best_fixed"])
    lm = by_name(o["methods"], "LM")
    if best is not NONE and lm["mean_r"] is not None:
        lines.append(f"LM − {best['method']} (the best fixed method by mean r): "
                     f"Δr = {lm['mean_r'] - best['mean_r']:+.3f}, geodesic error "
                     f"{lm['median_geo'] / best['median_geo']:.2f} ×, RMSE "
                     f"{lm['median_rmse'] / best['median_rmse']:.2f} ×.")
        lines.append("")


def segment_table(cv, lines):
    lines.append("| segment | LM r | LM RMSE | LM geo | PW r | PW geo | best fixed | its r | its RMSE | its geo |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|")
    for s in cv["per_segment"]:
        lm = by_name(s["methods"], "LM")
        pw = by_name(s["methods"], "PW")
        best = by_name(s["methods"], s["best_fixed"])
        lines.append(f"| {s['name']} | {fmt(lm['mean_r'], 3)} | {fmt(lm['median_rmse'], 1)} | "
                     f"{fmt(lm['median_geo'], 1)} | {fmt(pw['mean_r'], 3)} | {fmt(pw['median_geo'], 1)} | "
                     f"{s['best_fixed'] or 'n/a'} | {fmt(best['mean_r'], 3)} | {fmt(best['median_rmse'], 1)} | "
                     f"{fmt(best['median_geo'], 1)} |")
    lines.append("")


def fold_table(cv, lines):
    lines.append("| held out | LM r | LM geo | PW r | best fixed | its r | its geo |")
    lines.append("|---|---|---|---|---|---|---|")
    for f in cv["folds"]:
        lm = by_name(f["methods"], "LM")
        pw = by_name(f["methods"], "PW")
        best = by_name(f["methods"], f["best_fixed"])
        lines.append(f"| {f['name']} | {fmt(lm['mean_r'], 3)} | {fmt(lm['median_geo'], 1)} | "
                     f"{fmt(pw['mean_r'], 3)} | {f['best_fixed'] or 'n/a'} | {fmt(best['mean_r'], 3)} | "
                     f"{fmt(best['median_geo'], 1)} |")
    lines.append("")


def main(work, out):
    lines = ["# Beyond the seed: LM and PW on the real cohort", "",
             "Written by `scripts/beyond_seed.sh` from the cross-validation records that "
             "`kinframe-cli train --cv` stores in each model. Rows: each movement × analysed joint "
             "whose MB cohort-mean curve ranges over at least 30° on some axis, on that axis; a "
             "fold's r, RMSE and geodesic error are those of its held-out subjects. mean r: over "
             "the rows of all folds; RMSE and geo: medians over the same rows.", ""]
    for name, title in [("lm_subject_xgboost", "Leave one subject out, xgboost (the default learner)"),
                        ("lm_subject_ridge", "Leave one subject out, ridge regression (the baseline)"),
                        ("lm_movement_xgboost", "Leave one movement out, xgboost")]:
        model = json.load(open(f"{work}/{name}.json"))
        cv = model["cross_validation"]
        opts = model["options"]
        lines.append(f"## {title}")
        lines.append("")
        lines.append(f"Learner {opts['learner']}, base {model['base']}, "
                     f"{opts['rounds']} rounds of depth {opts['max_depth']} (xgboost), smoothing "
                     f"{opts['smoothing_samples']} samples; the final model (every subject) trained "
                     f"in {model['training_seconds']:.1f} s.")
        lines.append("")
        method_table(cv["overall"]["methods"], lines)
        lines.append("")
        goal_line(cv, lines)
        lines.append("Per fold:")
        lines.append("")
        fold_table(cv, lines)
        lines.append("Per segment (the analysed joints it is the child of):")
        lines.append("")
        segment_table(cv, lines)
    open(out, "w").write("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
