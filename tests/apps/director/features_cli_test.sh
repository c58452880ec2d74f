#!/usr/bin/env bash
# Ring 4: the feature level (thesis footnote 8) as a user reads it:
# `director serve --emulate` with a subject who looks at three targets and
# nods three times (data/look-and-nod.yaml), `director client --level
# features` connected to it and recording the session, then the same
# client in data-file mode on that recording. Both must report the three
# nods and the three looks, and the same features.
# Usage: features_cli_test.sh DIRECTOR RIG MOTION
set -euo pipefail
director=$1 rig=$2 motion=$3
dir=$(mktemp -d /tmp/director-features-cli-$$-XXXX)
server_pid=""
cleanup() {
  if [ -n "$server_pid" ]; then kill -INT "$server_pid" 2>/dev/null || true; fi
  rm -rf "$dir"
}
trap cleanup EXIT

started=$(date +%s.%N)
coproc SERVE { exec "$director" --log-level warn serve --rig "$rig" --emulate --motion "$motion" \
                 --listen 127.0.0.1:0 --status 0.2; }
server_pid=$SERVE_PID
exec {serve_out}<&"${SERVE[0]}"  # kept open if serve exits (bash then drops SERVE)
read -r -t 20 listening <&"$serve_out" || { echo "serve printed nothing"; exit 1; }
[[ "$listening" == "listening 127.0.0.1:"* ]] || { echo "serve said '$listening'"; exit 1; }
endpoint=${listening#listening }
# The motion's clock starts with serve; its looks begin at 5 s. Wait until
# the flock and the eye tracker (what EYE and HED depend on) are no longer
# stale in serve's status lines, then read until 9.5 s.
flock="" eye=""
while read -r -t 20 line <&"$serve_out"; do
  case "$line" in *"(stale)"*) continue ;; esac
  case "$line" in "status flock: "*) flock=yes ;; "status eye: "*) eye=yes ;; esac
  if [ -n "$flock" ] && [ -n "$eye" ]; then break; fi
done
running=$flock$eye
[ -n "$running" ] || { echo "serve stopped, or the flock or the eye never streamed"; exit 1; }
cat <&"$serve_out" > /dev/null &  # its further status lines, so serve never blocks on them
up=$(awk -v a="$started" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
echo "every device streams $up s after the start"
awk -v up="$up" 'BEGIN { exit !(up < 4.8) }' || { echo "the rig took too long to come up for the motion's looks"; exit 1; }
duration=$(awk -v up="$up" 'BEGIN { printf "%.2f", 9.5 - up }')
"$director" --log-level warn client --connect "$endpoint" --parts EYE,HED --rate 60 \
  --level features --duration "$duration" --record "$dir/session.bodydata" > "$dir/live.txt"
kill -INT "$server_pid"
wait "$server_pid" || true
server_pid=""
"$director" --log-level warn client --file "$dir/session.bodydata" --parts EYE,HED --speed max \
  --level features > "$dir/file.txt"
cat "$dir/live.txt"

nods=$(grep -c '^nod ' "$dir/live.txt" || true)
# The looks: fixations at (10, 5), (-6, -3) and (4, 0) degrees.
looks=0
for target in "azimuth 10.0 elevation 5.0" "azimuth -6.0 elevation -3.0" "azimuth 4.0 elevation 0.0"; do
  if grep -q "^fixation .* $target deg" "$dir/live.txt"; then looks=$((looks + 1)); fi
done
echo "live: $nods nods, $looks of the 3 looks"
[ "$nods" -eq 3 ] || { echo "expected 3 nods"; exit 1; }
[ "$looks" -eq 3 ] || { echo "expected the 3 looks"; exit 1; }
# The recording gives the same features: the same kinds in the same order,
# their edges within 50 ms (a record or three at 60 Hz) and their angles
# within 1 degree. (Not byte for byte: data-file mode counts time from the
# recording's own first record and the stream's last record may fall
# either side of the end.)
paste -d '|' <(grep -E '^(nod|fixation) ' "$dir/live.txt") <(grep -E '^(nod|fixation) ' "$dir/file.txt") |
  awk -F'|' '
    function parse(text, out,   f, n, span) {
      n = split(text, f, " "); out["kind"] = f[1]; split(f[2], span, "-")
      out["from"] = span[1]; out["to"] = span[2] + 0
      out["a"] = (f[1] == "nod") ? f[4] : f[6]; out["b"] = (f[1] == "nod") ? 0 : f[8]
    }
    function far(x, y, tol) { return (x - y > tol || y - x > tol) }
    { parse($1, l); parse($2, r); n++
      if ($2 == "" || l["kind"] != r["kind"] || far(l["from"], r["from"], 0.05) || far(l["to"], r["to"], 0.05) ||
          far(l["a"], r["a"], 1) || far(l["b"], r["b"], 1)) { print "differs: " $1 " / " $2; bad++ } }
    END { exit bad > 0 }' ||
  { echo "the recording's features differ from the live session's"; cat "$dir/file.txt"; exit 1; }
[ "$(grep -cE '^(nod|fixation) ' "$dir/live.txt")" -eq "$(grep -cE '^(nod|fixation) ' "$dir/file.txt")" ] ||
  { echo "the recording gives a different number of features"; cat "$dir/file.txt"; exit 1; }
echo "the recording gives the same features"
