#!/usr/bin/env bash
# README "Beyond the seed": LM and PW against every fixed method on a UI-PRMD folder (by default
# the shared subjects), leave-one-subject-out with xgboost and with the ridge baseline, and
# leave-one-movement-out; tables written to docs/beyond_the_seed.md from the models' own
# cross-validation records, and the model trained on every subject kept beside the session.
#   scripts/beyond_seed.sh [UI-PRMD-DIR] [WORK-DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dir="${1:-$here/../shared/real_samples/ui_prmd}"
work="${2:-$here/build/release/real_cohort}"
cli="$here/build/release/app/kinframe-cli"
[ -x "$cli" ] || bash "$here/scripts/build.sh" release
if [ ! -f "$work/session/session.json" ]; then
  bash "$here/scripts/real_cohort.sh" "$dir" "$work" > /dev/null
fi
if [ -z "${KINFRAME_PICTURES_ONLY:-}" ]; then # scripts/pictures.sh redraws the pictures only
  "$cli" train "$work/session" --out "$work/lm_subject_xgboost.json" --cv subject | tail -n 1
  "$cli" train "$work/session" --out "$work/lm_subject_ridge.json" --cv subject --learner ridge |
    tail -n 1
  "$cli" train "$work/session" --out "$work/lm_movement_xgboost.json" --cv movement | tail -n 1
  /usr/bin/python3 "$here/scripts/beyond_seed_tables.py" "$work" "$here/docs/beyond_the_seed.md"
  echo "tables: $here/docs/beyond_the_seed.md"
fi

# The picture: one subject's repetitions, with LM trained on the other subjects only.
held="${KINFRAME_HELD_SUBJECT:-s05}"
part="$work/without_$held"
rm -rf "$part"
for sub in Kinect/Positions Kinect/Angles Vicon/Positions; do
  mkdir -p "$part/UI-PRMD/$sub"
  for f in "$dir/$sub"/*; do
    case "$(basename "$f")" in *_"$held"_*) ;; *) ln -s "$f" "$part/UI-PRMD/$sub/";; esac
  done
done
"$cli" import uiprmd "$part/UI-PRMD" --out "$part/session" > /dev/null
"$cli" events auto "$part/session" > /dev/null
"$cli" train "$part/session" --out "$part/lm.json" | tail -n 1
edits="$work/session/kinframe.json"
cp "$edits" "$edits.before"
trap 'mv "$edits.before" "$edits"' EXIT # the session's own settings back, whatever happens
/usr/bin/python3 - "$edits" "$part/lm.json" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
e.setdefault("settings", {})["learned_model"] = sys.argv[2]
json.dump(e, open(sys.argv[1], "w"), indent=2)
PY
for joint in R_knee R_hip; do
  "$cli" plot "$work/session" --subject "$held" --movement m01 --trial 1 --panel angles \
    --scope subject --rows TP LM --joint "$joint" --size 1500x420 \
    --out "$here/docs/lm_${joint}_${held}.png"
done
echo "pictures: $here/docs/lm_R_knee_$held.png $here/docs/lm_R_hip_$held.png"
