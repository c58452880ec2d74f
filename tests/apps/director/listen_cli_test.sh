#!/usr/bin/env bash
# Ring 4: `director listen` as a user runs it. Speech is made here with
# espeak-ng and sox (nothing is shipped): "fly like this", then "map the
# body", each after 0.8 s of silence, in one WAV file whose layout is known.
#  1. --audio FILE --format json: the words and the commands with their
#     instants (within 0.25 s of where the speech was placed) and a summary.
#  2. --audio FILE (text): the same commands as text lines and a summary.
#  3. --mic DEVICE: the same audio captured through ALSA from a PCM defined
#     in a test-local configuration (ALSA_CONFIG_PATH): the `file` plugin's
#     `infile` in front of a `null` PCM, so the capture code runs without a
#     sound card; the same commands are heard.
#  4. A device that does not exist, and no input at all, are errors.
# Usage: listen_cli_test.sh DIRECTOR
set -euo pipefail
director=$(realpath "$1")
dir=$(mktemp -d "/tmp/director-listen-cli-$$-XXXX")
trap 'rm -rf "$dir"' EXIT
cd "$dir"

# The audio: 16 kHz mono s16 WAV and the same samples as raw for ALSA.
espeak-ng -v en-us+klatt2 -s 165 -w a.wav "fly like this"
espeak-ng -v en-us+klatt2 -s 165 -w b.wav "map the body"
sox -n -r 16000 -c 1 -b 16 gap.wav trim 0 0.8
for f in a b; do sox "$f.wav" -r 16000 -c 1 -b 16 "${f}16.wav"; done
sox gap.wav a16.wav gap.wav b16.wav gap.wav take.wav
sox take.wav -t raw -e signed-integer -b 16 -r 16000 -c 1 take.raw
# Where the speech starts: espeak-ng's own leading silence is what sox's
# silence effect trims (the bytes left after it, at 32000 bytes a second).
lead() {  # seconds of leading silence in a 16 kHz 16-bit mono file
  awk -v len="$(soxi -D "$1")" -v left="$(sox "$1" -t raw - silence 1 0.005 1% | wc -c)" \
    'BEGIN { printf "%.3f", len - left / 32000 }'
}
len_a=$(soxi -D a16.wav)
start_a=$(awk -v l="$(lead a16.wav)" 'BEGIN { printf "%.3f", 0.8 + l }')
start_b=$(awk -v a="$len_a" -v l="$(lead b16.wav)" 'BEGIN { printf "%.3f", 0.8 + a + 0.8 + l }')
echo "speech placed at $start_a s and $start_b s"

fail() { echo "FAIL: $*"; echo "--- output"; cat out.txt; exit 1; }
near() {  # near VALUE WANT TOLERANCE
  awk -v v="$1" -v w="$2" -v t="$3" 'BEGIN { d = v - w; if (d < 0) d = -d; exit !(d <= t) }'
}
field() {  # field JSON_LINE NAME: a number or a string
  sed -E "s/.*\"$2\":\"?([^\",}]*)\"?.*/\1/" <<<"$1"
}
check_commands() {  # the two commands, in order, at their places
  local fly map
  fly=$(grep '"type":"command"' out.txt | grep '"rule":"fly like this"' | head -1) || true
  map=$(grep '"type":"command"' out.txt | grep '"rule":"map the body"' | head -1) || true
  [[ -n "$fly" ]] || fail "no 'fly like this' command"
  [[ -n "$map" ]] || fail "no 'map the body' command"
  [[ $(grep -c '"type":"command"' out.txt) -eq 2 ]] || fail "not exactly two commands"
  near "$(field "$fly" start)" "$start_a" 0.25 || fail "fly like this starts at $(field "$fly" start)"
  near "$(field "$map" start)" "$start_b" 0.25 || fail "map the body starts at $(field "$map" start)"
  awk -v s="$(field "$fly" end)" -v h="$(field "$fly" heard)" 'BEGIN { exit !(h >= s && h - s < 1.0) }' ||
    fail "fly like this heard at $(field "$fly" heard), its words end at $(field "$fly" end)"
}

# 1. JSON lines from a file.
"$director" listen --audio take.wav --format json >out.txt 2>err.txt || fail "exit $?"
check_commands
for w in fly like this map the body; do
  grep -q "\"type\":\"word\".*\"word\":\"$w\"" out.txt || fail "no word '$w'"
done
summary=$(grep '"type":"summary"' out.txt) || fail "no summary"
near "$(field "$summary" audio_s)" "$(soxi -D take.wav)" 0.02 || fail "summary audio_s"
[[ $(field "$summary" commands) == 2 ]] || fail "summary commands"
echo "ok: --audio --format json"

# 2. Text.
"$director" listen --audio take.wav >out.txt 2>err.txt || fail "exit $?"
grep -qE '^command +[0-9.]+ +[0-9.]+ +fly like this +"fly like this"' out.txt || fail "text command line"
grep -qE '^word +[0-9.]+ +[0-9.]+ +body$' out.txt || fail "text word line"
grep -qE '^summary .* 2 commands' out.txt || fail "text summary"
echo "ok: --audio (text)"

# 3. The microphone path: an ALSA PCM that reads take.raw.
cat >asound.conf <<EOF
pcm.director_listen_test {
  type file
  slave { pcm { type null } }
  file "/dev/null"
  infile "$dir/take.raw"
  format "raw"
}
EOF
seconds=$(soxi -D take.wav)
ALSA_CONFIG_PATH="$dir/asound.conf" "$director" listen --mic director_listen_test \
  --seconds "$seconds" --format json >out.txt 2>err.txt || { cat err.txt; fail "--mic exit $?"; }
check_commands
grep -q '"delivered":' out.txt || fail "--mic: commands carry no delivery instant"
echo "ok: --mic through ALSA's file plugin"

# 4. Errors.
if ALSA_CONFIG_PATH="$dir/asound.conf" "$director" listen --mic no_such_pcm --seconds 1 >out.txt 2>err.txt; then
  fail "a missing device was accepted"
fi
grep -q "no_such_pcm" err.txt || { cat err.txt; fail "the error does not name the device"; }
if "$director" listen >out.txt 2>err.txt; then fail "no input was accepted"; fi
grep -q -- "--audio FILE or --mic" err.txt || fail "no usage reason"
echo "ok: errors"
