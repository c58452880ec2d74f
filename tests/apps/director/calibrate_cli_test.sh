#!/usr/bin/env bash
# Ring 4: `director calibrate body` end to end as a user runs it, with the
# scripted subject performing the poses (--emulate) in virtual time: a
# 168 cm person calibrated from the rig's 175 cm nominal subject must come
# out at 168 cm, in a subject file `director body calibration --check` accepts.
# Usage: calibrate_cli_test.sh DIRECTOR RIG
set -euo pipefail
director=$1 rig=$2
dir=$(mktemp -d /tmp/director-calibrate-cli-$$-XXXX)
trap 'rm -rf "$dir"' EXIT
"$director" body calibration --stature 168 --subject truth > "$dir/truth.yaml"
output=$("$director" --log-level warn calibrate body --rig "$rig" --emulate --virtual \
          --emulated-subject "$dir/truth.yaml" --subject ada -o "$dir/ada.yaml")
echo "$output" | tail -5
grep -q "step 2/2" <<<"$output" || { echo "no step 2/2 prompt"; exit 1; }
grep -q "held: spread" <<<"$output" || { echo "no accepted hold"; exit 1; }
"$director" body calibration --check "$dir/ada.yaml" > /dev/null
grep -Eq '^subject: "?ada"?$' "$dir/ada.yaml" || { echo "subject name missing"; cat "$dir/ada.yaml"; exit 1; }
stature=$(sed -n 's/^ *stature_cm: *\([0-9.]*\).*/\1/p' "$dir/ada.yaml" | head -1)
echo "calibrated stature: $stature cm (true 168)"
awk -v s="$stature" 'BEGIN { exit !(s > 167.9 && s < 168.1) }'
