#!/usr/bin/env bash
# An experiment binary interrupted by SIGINT keeps its finished particles, exits 130, and a run
# resumed with --resume ends with exactly the records of an uninterrupted run; two shards merged
# by partrace_merge give the same records too. Bad options exit 2.
# The report tool re-analyses the finished folder into a summary with every key of the schema.
# A folder holding results is never touched by a bad command line, by a new run without
# --overwrite, or by a resume or merge of a different run; an incomplete folder says so.
# Usage: interrupt_resume.sh BINARY MERGE_BINARY REPORT_BINARY WORK_DIR
set -euo pipefail
source "$(dirname "$0")/sigint_after_lines.sh"
binary=$1
merge=$2
report=$3
work=$4
rm -rf "$work"
mkdir -p "$work"
run=("$binary" --particles 600 --threads 2 --seed 3 --duration 10 --quiet)

"${run[@]}" --out "$work/full"
"$report" "$work/full" > /dev/null 2>&1
for key in partrace_version experiment configuration seed groups particles outcomes success numerical_failure success_rate \
           success_ci95 time_to_failure mean median sequence_clusters signature count novel_events outliers sensitivity \
           traces index group params outcome end_time event_count; do
  if ! grep -q "\"$key\":" "$work/full/summary.json"; then echo "the report's summary.json lacks \"$key\""; exit 1; fi
done

"${run[@]}" --out "$work/cut" &
pid=$!
# Interrupt once some particles are on disk.
sigint_after_lines "$pid" "$work/cut/traces.jsonl" 10 400
if [ "$status" -ne 130 ]; then echo "expected exit status 130 after SIGINT, got $status"; exit 1; fi
kept=$(($(wc -l < "$work/cut/traces.jsonl") - 1))
if [ "$kept" -le 0 ] || [ "$kept" -ge 600 ]; then echo "expected some but not all of 600 particles kept, got $kept"; exit 1; fi
if [ -e "$work/cut/summary.json" ]; then echo "an interrupted run must not write summary.json"; exit 1; fi

# The interrupted folder is incomplete, and its report says so.
cp -r "$work/cut" "$work/partial"
"$report" "$work/partial" > /dev/null 2> "$work/partial.err"
if ! grep -q '"complete": false' "$work/partial/summary.json" ||
   ! grep -q "incomplete: $((600 - kept)) of its particles are missing" "$work/partial.err"; then
  echo "the report of an incomplete folder must say so"; cat "$work/partial.err"; exit 1
fi

"${run[@]}" --out "$work/cut" --resume
if ! cmp -s <(sort "$work/full/traces.jsonl") <(sort "$work/cut/traces.jsonl"); then
  echo "the resumed run's records differ from the uninterrupted run's"; exit 1
fi
if ! cmp -s <(sort "$work/full/traces.csv") <(sort "$work/cut/traces.csv"); then
  echo "the resumed run's telemetry differs from the uninterrupted run's"; exit 1
fi

shard=("$binary" --particles 600 --threads 1 --seed 3 --duration 10 --quiet)
"${shard[@]}" --shard 0/2 --out "$work/shard0"
"${shard[@]}" --shard 1/2 --out "$work/shard1"
set +e
"$merge" "$work/missing" "$work/shard0" 2> "$work/missing.err"
status=$?
set -e
if [ "$status" -ne 1 ] || ! grep -q "shard 1/2 is missing" "$work/missing.err" || [ -e "$work/missing" ]; then
  echo "merging without shard 1/2 must fail naming it and write nothing (status $status)"; cat "$work/missing.err"; exit 1
fi
"$merge" "$work/merged" "$work/shard0" "$work/shard1" 2> /dev/null
for file in traces.jsonl traces.csv; do
  if ! cmp -s <(sort "$work/full/$file") <(sort "$work/merged/$file"); then
    echo "two merged shards wrote a different $file than the whole run"; exit 1
  fi
done

# Bad command lines exit 2 and leave an earlier run's folder as it was.
snapshot() { (cd "$1" && find . -type f -exec sha256sum {} + | sort); }
before=$(snapshot "$work/full")
for bad in "--particles 0" "--bogus" "--shard 3/2" "--duration -1" "--threads 4294967297" "--particles 5abc" \
           "--duration 1e300" "--resume --overwrite" "" "--particles 601 --resume" "--seed 4 --resume"; do
  set +e
  # shellcheck disable=SC2086
  "$binary" --particles 600 --seed 3 --duration 10 --quiet $bad --out "$work/full" > /dev/null 2> "$work/bad.err"
  status=$?
  set -e
  if [ "$status" -ne 2 ]; then echo "'$bad' should exit 2, got $status"; cat "$work/bad.err"; exit 1; fi
  if [ "$(snapshot "$work/full")" != "$before" ]; then echo "'$bad' changed the earlier run's folder"; exit 1; fi
done
if ! grep -q "particles = 600 there, 601 here" <("$binary" --particles 601 --seed 3 --duration 10 --quiet --resume --out "$work/full" 2>&1); then
  echo "a resume with another particle count must name the difference"; exit 1
fi
sort "$work/full/traces.jsonl" > "$work/records_before"
"${run[@]}" --out "$work/full" --overwrite
if ! cmp -s "$work/records_before" <(sort "$work/full/traces.jsonl"); then
  echo "--overwrite must replace the run with the same records"; exit 1
fi

for help_binary in "$binary" "$merge" "$report"; do
  if ! "$help_binary" --help > /dev/null; then echo "$help_binary --help must exit 0"; exit 1; fi
done
echo "interrupt_resume: kept $kept of 600 at SIGINT; the resumed run and two merged shards match the whole run"
