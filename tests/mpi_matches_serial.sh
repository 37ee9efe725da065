#!/usr/bin/env bash
# Two MPI ranks give the same traces, bit for bit, as one process with the same seed; a rank that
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
echo "mpi_matches_serial: 2 ranks and 1 process wrote identical traces; a failing rank ended the job"
