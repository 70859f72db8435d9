#!/usr/bin/env bash
# Every picture of the README, regenerated from the current release build into docs/:
#   scripts/pictures.sh [WORK-DIR]
# The sessions it draws are made first (the demo, a 6-subject simulated session, KERAAL ELK and
# the shared UI-PRMD subjects under WORK-DIR); window pictures run under xvfb-run, the report's
# pages go through pdftoppm, the wizard's pages come from its GUI test. The LM pictures of
# "Beyond the seed" are redrawn by scripts/beyond_seed.sh with KINFRAME_PICTURES_ONLY=1.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="${1:-$here/build/release/pictures}"
shared="$here/../shared/real_samples"
build="$here/build/release"
bash "$here/scripts/build.sh" release > /dev/null
gui="$build/app/kinframe"
cli="$build/app/kinframe-cli"
docs="$here/docs"
mkdir -p "$work"
xvfb() { xvfb-run -a -s "-screen 0 1920x1200x24 -nolisten tcp" "$@"; }
window() { # OUT SIZE SESSION [more options]
  local out="$1" size="$2" session="$3"
  shift 3
  xvfb "$gui" --smoke-test "$docs/$out" --size "$size" "$@" "$session" > /dev/null 2>&1 ||
    { echo "pictures.sh: the window picture $out failed" >&2; exit 1; }
  echo "$docs/$out"
}

# The sessions.
demo="$here/sample_sessions/demo"
[ -f "$demo/session.json" ] || "$cli" simulate --preset demo --out "$demo" --quiet
six="$work/six"
[ -f "$six/session.json" ] ||
  "$cli" simulate --subjects 6 --repetitions 5 --seed 7 --movements knee_flexion elbow_flexion \
    --out "$six" --quiet
elk="$work/elk"
if [ ! -f "$elk/session.json" ]; then
  "$cli" import keraal "$shared/keraal" --out "$elk" > /dev/null
  "$cli" events auto "$elk" > /dev/null
fi
uiprmd="$work/uiprmd"
if [ ! -f "$uiprmd/session.json" ]; then
  "$cli" import uiprmd "$shared/ui_prmd" --out "$uiprmd" > /dev/null
  "$cli" events auto "$uiprmd" > /dev/null
fi

# The window and its tabs on the demo session.
window main_window.png 1400x900 "$demo" --tab Sync --percent 40
for tab in Sync Angles Statistics Quality; do
  lower="$(echo "$tab" | tr '[:upper:]' '[:lower:]')"
  window "tab_$lower.png" 1400x900 "$demo" --tab "$tab" --percent 40
done
window tab_agreement_na.png 1400x900 "$demo" --tab Agreement
window tab_agreement.png 1500x1000 "$six" --tab Agreement
window keraal_elk.png 1400x900 "$elk" --tab Angles --percent 50
window uiprmd_window.png 1600x1000 "$uiprmd" --tab Angles --percent 50

# Offscreen drawings of the command line.
"$cli" plot "$six" --subject S01 --movement knee_flexion --trial 1 --panel agreement --rows selected PT KS \
  --size 1300x680 --out "$docs/panel_agreement.png" > /dev/null
echo "$docs/panel_agreement.png"
xvfb "$cli" snapshot --demo-scene --out "$docs/demo_scene.png" --size 640x480 > /dev/null
echo "$docs/demo_scene.png"
xvfb "$cli" snapshot "$demo" --subject S01 --movement knee_flexion --trial 1 --frame 330 \
  --camera side --size 900x700 --out "$docs/view3d_knee.png" > /dev/null
echo "$docs/view3d_knee.png"
xvfb "$cli" snapshot "$uiprmd" --subject s02 --movement m01 --trial 1 --frame 200 --size 800x640 \
  --out "$docs/uiprmd_scene.png" > /dev/null
echo "$docs/uiprmd_scene.png"

# The report's first page and the first movement page.
"$cli" report "$demo" --out "$work/report.pdf" --quiet
pdftoppm -png -r 90 -f 1 -l 2 "$work/report.pdf" "$work/report"
page() { ls "$work"/report-*"$1".png | head -n 1; }
cp "$(page 1)" "$docs/report_page1.png"
cp "$(page 2)" "$docs/report_movement.png"
echo "$docs/report_page1.png $docs/report_movement.png"

# The New-session wizard's five pages, as its GUI test drives it.
(cd "$build" && xvfb tests/test_gui --gtest_filter='Gui.NewSessionWizardTakesAFolder*' > /dev/null)
for n in 1 2 3 4 5; do
  cp "$build/Testing/Temporary/gui/wizard_pages/wizard_$n.png" "$docs/wizard_$n.png"
done
echo "$docs/wizard_1.png … wizard_5.png"

# LM against the best fixed method, one held-out subject (README "Beyond the seed").
KINFRAME_PICTURES_ONLY=1 bash "$here/scripts/beyond_seed.sh" "$shared/ui_prmd" "$work/real_cohort"
