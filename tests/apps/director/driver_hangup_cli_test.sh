#!/usr/bin/env bash
# Ring 3: `director <device> read` when its link goes away. Start the
# emulator, read from it until the first sample line (no sleeps), then kill
# the emulator: its pty closes as a cable pulled out would, and the read
# must end at once (not at --duration) with exit status 1 and the reason.
# Usage: driver_hangup_cli_test.sh DIRECTOR DEVICE EXPECTED_REGEX [READ_ARGS...]
set -euo pipefail
director=$1 device=$2 expected=$3
shift 3
link="/tmp/director-hangup-cli-$device-$$"
errors="/tmp/director-hangup-cli-$device-$$.err"
coproc EMU { exec "$director" --log-level warn emulate "$device" --link "pty:$link"; }
emulator_pid=$EMU_PID
trap 'kill -KILL $emulator_pid 2>/dev/null || true; rm -f "$errors"' EXIT
read -r -t 10 announced <&"${EMU[0]}"
coproc READ { exec "$director" --log-level warn "$device" read --link "serial:$link" --duration 60 "$@" 2>"$errors"; }
reader_pid=$READ_PID
reader_out=${READ[0]}
seen=0
while read -r -t 15 line <&"$reader_out"; do
  if [[ $line =~ $expected ]]; then seen=1; break; fi
done
[[ $seen == 1 ]] || { echo "no sample line from the read"; cat "$errors"; exit 1; }
kill -KILL "$emulator_pid"
start=$SECONDS
# Everything the read still prints, to its end (it closes its output when it exits).
while read -r -t 15 line <&"$reader_out"; do :; done
status=0
wait "$reader_pid" || status=$?
elapsed=$((SECONDS - start))
echo "read exited $status ${elapsed}s after the hang-up"
grep -E "the read failed" "$errors" || { echo "no reason given:"; cat "$errors"; exit 1; }
[[ $status == 1 ]] || { echo "expected exit status 1, got $status"; exit 1; }
[[ $elapsed -lt 10 ]] || { echo "the read took ${elapsed}s to notice"; exit 1; }
