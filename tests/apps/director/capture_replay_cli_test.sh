#!/usr/bin/env bash
# Ring 3: a driver regression-tested against a capture, as gpsd does with
# its logs (README "Byte captures"). `director glove
# read --capture` records a whole session with `director emulate glove`
# (standing in for the real glove, its fingers flapping); `director emulate
# --replay` then plays the capture on a pty in the glove's place, answering
# the driver's set-up commands from it; the same driver reads it again and must decode the same
# records, in the same order. No sleeps: each step waits for a line.
# Usage: capture_replay_cli_test.sh DIRECTOR
set -euo pipefail
director=$1
dir=$(mktemp -d /tmp/director-replay-cli-$$-XXXX)
emulator_pid=""
cleanup() {
  if [ -n "$emulator_pid" ]; then kill -INT "$emulator_pid" 2>/dev/null || true; fi
  rm -rf "$dir"
}
trap cleanup EXIT

# start_emulator LINK ARGS...: the emulator in the background, once its
# `link ... PATH` line says the pty is there.
start_emulator() {
  local link=$1
  shift
  coproc EMU { exec "$director" --log-level warn emulate "$@" --link "pty:$link"; }
  emulator_pid=$EMU_PID
  local announced
  read -r -t 10 announced <&"${EMU[0]}"
  [[ "${announced##* }" == "$link" ]] || { echo "emulator said '$announced', expected a link at $link"; exit 1; }
}
stop_emulator() {
  kill -INT "$emulator_pid"
  wait "$emulator_pid" || true
  emulator_pid=""
}
# The raw sensor values of each record line, in order ('glove right #N raw v1 ... v18').
raw_records() { sed -n 's/.* raw \([0-9 ]*\) device_s.*/\1/p'; }

start_emulator "$dir/glove" glove --hand right --motion flap-fingers
"$director" --log-level warn glove read --link "serial:$dir/glove" --hand right --duration 1.5 \
  --capture "$dir/glove.cap" > "$dir/live.txt"
stop_emulator
"$director" capture show "$dir/glove.cap" > "$dir/show.txt"
head -3 "$dir/show.txt"

start_emulator "$dir/replay" --replay "$dir/glove.cap"
"$director" --log-level warn glove read --link "serial:$dir/replay" --hand right --duration 1.5 \
  > "$dir/replayed.txt"
stop_emulator

raw_records < "$dir/live.txt" > "$dir/live.raw"
raw_records < "$dir/replayed.txt" > "$dir/replayed.raw"
live=$(wc -l < "$dir/live.raw") replayed=$(wc -l < "$dir/replayed.raw")
echo "records: $live read live and captured, $replayed read from the replay"
[ "$live" -ge 50 ] || { head -5 "$dir/live.txt"; echo "too few live records"; exit 1; }
# The emulated hand's noise makes the records differ, so order is tested too.
distinct=$(sort -u "$dir/live.raw" | wc -l)
[ "$distinct" -ge $((live / 2)) ] || { echo "only $distinct distinct records: the comparison would prove little"; exit 1; }
# The replay's records are the capture's, from its first, in order (its
# timing may let the second read end a record or two sooner).
[ "$replayed" -ge $((live * 9 / 10)) ] || { echo "the replay gave too few records"; exit 1; }
head -n "$replayed" "$dir/live.raw" | cmp - "$dir/replayed.raw" ||
  { diff <(head -n "$replayed" "$dir/live.raw") "$dir/replayed.raw" | head; echo "the replayed records differ"; exit 1; }
echo "the replayed records are the captured ones"
