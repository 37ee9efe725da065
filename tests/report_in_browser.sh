#!/usr/bin/env bash
# Opens report.html of small runs in headless Chromium and checks, through the status the page
# writes into its DOM once it is ready, that it shows what the folder holds: the particles listed
# are those of poses.jsonl (less those the page says it left out), the bodies drawn those of the
# particles shown, the events on the timeline those of the selected particle in traces.jsonl, the
# search results those of summary.json; that stepping to a time draws the recorded pose of a
# probe body (to float precision); that a screenshot of the scene is not blank; and that a folder
# without poses.jsonl gets a summary-only report saying why. The arm,
# quadruped and MJCF (humanoid) pages are opened too: ready, bodies drawn, contact events listed
# and a scene that is not blank. MJCF_PARTICLES is "none" when partrace was built without MuJoCo.
# Exits 77 (CTest's skip) when no browser or no python3 is installed.
#
#   report_in_browser.sh CUSTOM_PARTICLE WALKER_PARTICLES PARTRACE_REPORT ARM_PICK QUADRUPED_CURB MJCF_PARTICLES WORK_DIR
set -euo pipefail
if [ $# -ne 7 ]; then
  echo "usage: $0 CUSTOM_PARTICLE WALKER_PARTICLES PARTRACE_REPORT ARM_PICK QUADRUPED_CURB MJCF_PARTICLES WORK_DIR" >&2
  exit 2
fi
custom_particle=$1 walker_particles=$2 partrace_report=$3 arm_pick=$4 quadruped_curb=$5 mjcf_particles=$6 work=$7
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  echo "SKIPPED: no chromium on this machine (scripts/install-deps installs it); report.html was not checked in a browser"
  exit 77
fi
if ! command -v python3 > /dev/null; then
  echo "SKIPPED: no python3 to read the page's status and the screenshot"
  exit 77
fi
checks=$(dirname "$0")/report_in_browser.py
rm -rf "$work"
mkdir -p "$work"

# Headless Chromium with no network, no profile and software WebGL (SwiftShader).
run_browser() {  # URL then --dump-dom and/or --screenshot=FILE (one launch does both)
  local profile url=$1
  shift
  profile=$(mktemp -d)
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync --user-data-dir="$profile" \
    --use-gl=swiftshader --enable-unsafe-swiftshader --window-size=1280,900 --virtual-time-budget=10000 \
    "$@" "$url" 2> "$work/browser.log"
  rm -rf "$profile"
}

# The tutorial (bodies without shapes, no contacts; a search in its summary) and the walker
# (contact events), with a probe.
"$custom_particle" --particles 12 --duration 3 --seed 3 --search subset --budget 60 --out "$work/cart_pole" --quiet
"$walker_particles" --particles 6 --duration 4 --out "$work/walker" --quiet
for folder in cart_pole walker; do
  dir="$work/$folder"
  run_browser "file://$dir/report.html" --dump-dom --screenshot="$dir/screenshot.png" > "$dir/dom.html"
  probe=$(python3 "$checks" probe-of "$dir")
  run_browser "file://$dir/report.html#probe=$probe" --dump-dom > "$dir/probe.html"
  python3 "$checks" replay "$dir" "$dir/dom.html" "$dir/probe.html" "$dir/screenshot.png"
done

# The arm (two plans), the quadruped at the curb (three step heights) and an MJCF model, tiny runs.
"$arm_pick" --particles 2 --duration 0.1 --out "$work/arm" --quiet > /dev/null
"$quadruped_curb" --particles 1 --duration 0.5 --out "$work/quadruped" --quiet > /dev/null
# Their own tables, written by their after_analysis steps: a header and one row per particle.
for table in arm/failure_classes.csv:4 quadruped/curb_strikes.csv:3; do
  rows=$(($(wc -l < "$work/${table%:*}") - 1))
  if [ "$rows" -ne "${table#*:}" ]; then
    echo "FAIL: $work/${table%:*} has $rows rows, expected ${table#*:}"
    exit 1
  fi
done
folders="arm quadruped"
if [ "$mjcf_particles" != none ]; then
  "$mjcf_particles" --particles 2 --duration 0.3 --out "$work/mjcf" --quiet 2> "$work/mjcf.log"
  folders="$folders mjcf"
fi
for folder in $folders; do
  dir="$work/$folder"
  run_browser "file://$dir/report.html" --dump-dom --screenshot="$dir/screenshot.png" > "$dir/dom.html"
  python3 "$checks" replay "$dir" "$dir/dom.html" - "$dir/screenshot.png"
done

# An older folder: no poses.jsonl.
cp -r "$work/cart_pole" "$work/no_poses"
rm "$work/no_poses/poses.jsonl" "$work/no_poses/report.html"
"$partrace_report" "$work/no_poses" > /dev/null
run_browser "file://$work/no_poses/report.html" --dump-dom > "$work/no_poses/dom.html"
python3 "$checks" summary-only "$work/no_poses" "$work/no_poses/dom.html"
echo "report.html checked in $("$browser" --version 2> /dev/null | head -1)"
