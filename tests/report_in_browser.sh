#!/usr/bin/env bash
# Opens report.html of small runs in headless Chromium and checks, through the status the page
# writes into its DOM once it is ready, that it shows what the folder holds: the particles listed
# are those of poses.jsonl, the bodies drawn those of the particles shown, the events on the
# timeline those of the selected particle in traces.jsonl; that stepping to a time draws the
# recorded pose of a probe body (to float precision); that a screenshot of the scene is not
# blank; and that a folder without poses.jsonl gets a summary-only report saying why.
# Exits 77 (CTest's skip) when no browser or no python3 is installed.
#
#   report_in_browser.sh CUSTOM_PARTICLE WALKER_PARTICLES PARTRACE_REPORT WORK_DIR
set -euo pipefail
if [ $# -ne 4 ]; then
  echo "usage: $0 CUSTOM_PARTICLE WALKER_PARTICLES PARTRACE_REPORT WORK_DIR" >&2
  exit 2
fi
custom_particle=$1 walker_particles=$2 partrace_report=$3 work=$4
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
run_browser() {  # URL then --dump-dom or --screenshot=FILE
  local profile
  profile=$(mktemp -d)
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync --user-data-dir="$profile" \
    --use-gl=swiftshader --enable-unsafe-swiftshader --window-size=1280,900 --virtual-time-budget=10000 \
    "$2" "$1" 2> "$work/browser.log"
  rm -rf "$profile"
}

# The tutorial (bodies without shapes, no contacts) and the walker (contact events).
"$custom_particle" --particles 12 --duration 3 --seed 3 --out "$work/cart_pole" --quiet
"$walker_particles" --particles 6 --duration 4 --out "$work/walker" --quiet
for folder in cart_pole walker; do
  dir="$work/$folder"
  run_browser "file://$dir/report.html" --dump-dom > "$dir/dom.html"
  probe=$(python3 "$checks" probe-of "$dir")
  run_browser "file://$dir/report.html#probe=$probe" --dump-dom > "$dir/probe.html"
  run_browser "file://$dir/report.html" --screenshot="$dir/screenshot.png" > /dev/null
  python3 "$checks" replay "$dir" "$dir/dom.html" "$dir/probe.html" "$dir/screenshot.png"
done

# An older folder: no poses.jsonl.
cp -r "$work/cart_pole" "$work/no_poses"
rm "$work/no_poses/poses.jsonl" "$work/no_poses/report.html"
"$partrace_report" "$work/no_poses" > /dev/null
run_browser "file://$work/no_poses/report.html" --dump-dom > "$work/no_poses/dom.html"
python3 "$checks" summary-only "$work/no_poses" "$work/no_poses/dom.html"
echo "report.html checked in $("$browser" --version 2> /dev/null | head -1)"
