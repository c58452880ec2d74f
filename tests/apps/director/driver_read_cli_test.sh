#!/usr/bin/env bash
# Ring 3: `director <device> read` as a user runs it against `director
# emulate <device>`: start the emulator, wait for its `link <unit> <path>`
# line (no sleeps), read for a while with the driver command, check it
# printed samples and exited 0, then stop the emulator with SIGINT.
# Usage: driver_read_cli_test.sh DIRECTOR DEVICE EXPECTED_REGEX [READ_ARGS...]
set -euo pipefail
director=$1 device=$2 expected=$3
shift 3
link="/tmp/director-read-cli-$device-$$"
coproc EMU { exec "$director" --log-level warn emulate "$device" --link "pty:$link"; }
emulator_pid=$EMU_PID
trap 'kill -INT $emulator_pid 2>/dev/null || true' EXIT
read -r -t 10 announced <&"${EMU[0]}"
path=${announced##* }
[[ "$path" == "$link" ]] || { echo "emulator said '$announced', expected a link at $link"; exit 1; }
output=$("$director" --log-level warn "$device" read --link "serial:$link" "$@")
lines=$(grep -cE "$expected" <<<"$output" || true)
echo "$lines sample lines matching /$expected/"
[[ $lines -ge 10 ]] || { echo "$output" | head -20; exit 1; }
kill -INT "$emulator_pid"
trap - EXIT
wait "$emulator_pid"
