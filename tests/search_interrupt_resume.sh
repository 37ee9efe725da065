#!/usr/bin/env bash
# `--search subset` interrupted by SIGINT once search_journal.tsv holds some evaluations exits
# 130; rerun with --resume it reads them back and writes the failure_probability block of
# summary.json (estimate, cv, ci95, simulations, and the rest) of an uninterrupted run, bit for bit.
# Exits 77 (CTest's skip) when no python3 is installed to read summary.json.
# Usage: search_interrupt_resume.sh BINARY WORK_DIR
set -euo pipefail
source "$(dirname "$0")/sigint_after_lines.sh"
binary=$1
work=$2
if ! command -v python3 > /dev/null; then
  echo "SKIPPED: no python3 to read summary.json"; exit 77
fi
rm -rf "$work"
mkdir -p "$work"
run=("$binary" --particles 100 --threads 2 --seed 5 --search subset --quiet)

"${run[@]}" --out "$work/full"
"${run[@]}" --out "$work/cut" &
pid=$!
# Interrupt once the search has journalled some evaluations.
journal="$work/cut/search_journal.tsv"
sigint_after_lines "$pid" "$journal" 20 1000
if [ "$status" -ne 130 ]; then echo "expected exit status 130 after SIGINT during the search, got $status"; exit 1; fi
journalled=$(wc -l < "$journal")
"${run[@]}" --out "$work/cut" --resume
# Read back, not simulated again: the resumed journal holds each evaluation once, as the full run's does.
if [ "$(wc -l < "$journal")" -ne "$(wc -l < "$work/full/search_journal.tsv")" ]; then
  echo "the resumed journal has $(wc -l < "$journal") lines, the uninterrupted run's $(wc -l < "$work/full/search_journal.tsv")"; exit 1
fi

block() {
  python3 -c 'import json, sys
groups = json.load(open(sys.argv[1]))["groups"]
for group in groups:
    estimate = group["failure_probability"]
    for key in ("estimate", "cv", "ci95", "simulations"):
        if key not in estimate: sys.exit("summary.json: failure_probability lacks " + key)
    print(json.dumps(estimate, sort_keys=True))' "$1"
}
full=$(block "$work/full/summary.json")
resumed=$(block "$work/cut/summary.json")
if [ "$full" != "$resumed" ]; then
  echo "the resumed search's failure_probability differs from the uninterrupted run's:"
  echo "uninterrupted: $full"; echo "resumed:       $resumed"; exit 1
fi
echo "search_interrupt_resume: interrupted with $journalled journal lines; the resumed search matches the uninterrupted one"
