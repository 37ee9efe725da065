# Sourced by the interrupt tests. sigint_after_lines PID FILE LINES TRIES: waits (TRIES x 20 ms at
# most, whatever the machine's speed) until FILE holds more than LINES lines, sends SIGINT to PID,
# waits for it and sets `status` to its exit status.
sigint_after_lines() {
  local pid=$1 file=$2 lines=$3 tries=$4
  for _ in $(seq 1 "$tries"); do
    if [ -f "$file" ] && [ "$(wc -l < "$file")" -gt "$lines" ]; then break; fi
    sleep 0.02
  done
  kill -INT "$pid"
  set +e
  wait "$pid"
  status=$?
  set -e
}
