#!/usr/bin/env bash
# Ring 4: `director calibrate glove` and `director calibrate eye` end to end
# as a user runs them, the scripted subject performing the poses (--emulate)
# in virtual time. The emulated person is not the rig's nominal subject:
# their right glove's fore.mcp sensor has offset 90 and gain 0.6 deg/count
# (nominal 73 and 0.68), and their pupil-CR offsets are 1.25 times the
# nominal table's. The calibration must find those values, not the nominal.
# Usage: calibrate_devices_cli_test.sh DIRECTOR RIG glove|eye
set -euo pipefail
director=$1 rig=$2 procedure=$3
dir=$(mktemp -d /tmp/director-calibrate-devices-$$-XXXX)
trap 'rm -rf "$dir"' EXIT
"$director" body calibration --subject nominal > "$dir/nominal.yaml"

case "$procedure" in
  glove)
    # The right glove's fore.mcp line (the second fore.mcp of the file).
    awk '/^  right:/ { right = 1 } right && /fore\.mcp:/ && !done {
           sub(/\{offset: [^,]*, gain_deg_per_count: [^}]*\}/, "{offset: 90, gain_deg_per_count: 0.6}"); done = 1 }
         { print }' "$dir/nominal.yaml" > "$dir/truth.yaml"
    ;;
  eye)
    # Every raw_px of the nine-point table, times 1.25.
    awk '/raw_px: \[/ { match($0, /raw_px: \[[^]]*\]/); inner = substr($0, RSTART + 9, RLENGTH - 10);
           split(inner, v, ", "); $0 = substr($0, 1, RSTART - 1) sprintf("raw_px: [%.6f, %.6f]", v[1] * 1.25, v[2] * 1.25) substr($0, RSTART + RLENGTH) }
         { print }' "$dir/nominal.yaml" > "$dir/truth.yaml"
    ;;
  *) echo "usage: $0 DIRECTOR RIG glove|eye" >&2; exit 2 ;;
esac
if cmp -s "$dir/nominal.yaml" "$dir/truth.yaml"; then echo "the true subject was not made"; exit 1; fi
"$director" body calibration --check "$dir/truth.yaml" > /dev/null

output=$("$director" --log-level warn calibrate "$procedure" --rig "$rig" --emulate --virtual \
          --emulated-subject "$dir/truth.yaml" --subject ada -o "$dir/ada.yaml")
echo "$output" | tail -4
grep -q "held: spread" <<<"$output" || { echo "no accepted hold"; exit 1; }
"$director" body calibration --check "$dir/ada.yaml" > /dev/null

case "$procedure" in
  glove)
    line=$(awk '/^  right:/ { right = 1 } right && /fore\.mcp:/ { print; exit }' "$dir/ada.yaml")
    echo "calibrated: $line (true: offset 90, gain 0.6)"
    offset=$(sed -n 's/.*offset: \([-0-9.e]*\),.*/\1/p' <<<"$line")
    gain=$(sed -n 's/.*gain_deg_per_count: \([-0-9.e]*\)}.*/\1/p' <<<"$line")
    # Within a count of the offset and 2 % of the gain (the raw counts are whole).
    awk -v o="$offset" -v g="$gain" 'BEGIN { exit !(o > 89 && o < 91 && g > 0.588 && g < 0.612) }'
    ;;
  eye)
    # Each of the nine points within 0.3 px of the truth (the tracker reports tenths of a pixel).
    paste <(grep -o 'raw_px: \[[^]]*\]' "$dir/truth.yaml") <(grep -o 'raw_px: \[[^]]*\]' "$dir/ada.yaml") |
      tr -d '[],' | awk '{ n++; dx = $2 - $5; dy = $3 - $6; d = sqrt(dx * dx + dy * dy); if (d > worst) worst = d }
                         END { printf "eye table: %d points, worst %.3f px from the truth\n", n, worst; exit !(n == 9 && worst < 0.3) }'
    ;;
esac
