#!/usr/bin/env bash
# Two MPI ranks give the same traces, bit for bit, as one process with the same seed, also when
# --until-ci grows the run in rounds (--shard and --resume are refused then); a rank that
# fails (rank 0 cannot create its output folder) ends the whole job with its message.
# Usage: mpi_matches_serial.sh MPIEXEC MPI_BINARY SERIAL_BINARY WORK_DIR
set -euo pipefail
mpiexec=$1
mpi_binary=$2
serial_binary=$3
work=$4
rm -rf "$work"
mkdir -p "$work"
options=(--particles 40 --threads 1 --seed 5 --duration 5 --quiet)
"$serial_binary" "${options[@]}" --out "$work/serial"
"$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$mpi_binary" "${options[@]}" --out "$work/mpi"
for file in traces.jsonl traces.csv; do
  if ! cmp -s <(sort "$work/serial/$file") <(sort "$work/mpi/$file"); then
    echo "2 MPI ranks wrote a different $file than 1 process"; exit 1
  fi
done
# --until-ci: each round split over the ranks, the next planned from every rank's outcomes; the
# width takes 3 rounds of 40 here, and the traces must be one process's.
"$serial_binary" "${options[@]}" --until-ci 0.1 --out "$work/serial_until"
"$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$mpi_binary" "${options[@]}" --until-ci 0.1 --out "$work/mpi_until"
rounds=$((($(wc -l < "$work/serial_until/traces.jsonl") - 1) / 40))
if [ "$rounds" -lt 2 ]; then echo "--until-ci 0.1 should take more than one round of 40 particles, took $rounds"; exit 1; fi
for file in traces.jsonl traces.csv; do
  if ! cmp -s <(sort "$work/serial_until/$file") <(sort "$work/mpi_until/$file"); then
    echo "2 MPI ranks with --until-ci wrote a different $file than 1 process"; exit 1
  fi
done
set +e
"$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$mpi_binary" "${options[@]}" --until-ci 0.1 --shard 0/2 --out "$work/mpi_shard" \
  2> "$work/mpi_shard.err"
status=$?
set -e
if [ "$status" -ne 2 ] || [ -e "$work/mpi_shard" ]; then
  echo "--until-ci with --shard must be refused (exit 2) before any folder is made, got $status"; cat "$work/mpi_shard.err"; exit 1
fi
set +e
"$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$mpi_binary" "${options[@]}" --until-ci 0.1 --resume --out "$work/mpi_until" \
  2> "$work/mpi_resume.err"
status=$?
set -e
if [ "$status" -ne 2 ] || ! grep -q "cannot be combined with several MPI ranks" "$work/mpi_resume.err"; then
  echo "--resume with several MPI ranks must be refused (exit 2) naming why, got $status"; cat "$work/mpi_resume.err"; exit 1
fi
touch "$work/not_a_folder"
set +e
timeout 120 "$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$mpi_binary" "${options[@]}" --out "$work/not_a_folder/out" \
  2> "$work/failed_rank.err"
status=$?
set -e
if [ "$status" -eq 0 ] || [ "$status" -eq 124 ] || ! grep -q "cannot create output folder" "$work/failed_rank.err"; then
  echo "a failing rank 0 must end the whole job with its message (exit status $status, 124 = still waiting after 120 s)"
  cat "$work/failed_rank.err"; exit 1
fi
echo "mpi_matches_serial: 2 ranks and 1 process wrote identical traces, also in $rounds rounds of --until-ci; a failing rank ended the job"
