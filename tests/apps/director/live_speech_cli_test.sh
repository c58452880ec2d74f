#!/usr/bin/env bash
# Ring 4: `director live` hearing speech through the recogniser, as a user
# runs it. The speech is made here with espeak-ng and sox: "direct a bee",
# then "fly", each after silence, in one WAV file.
#  1. --speech FILE: the file is played on the wall clock from time 0 (the
#     rig streaming); the recogniser's utterances reach the controller,
#     which sends the bee `fly 30 0.5 0.5 0.5 0.5`; the two utterances lie
#     as far apart on the log's timeline (CLOCK_MONOTONIC seconds) as they
#     were spoken, within 0.35 s.
#  2. --mic DEVICE: the same audio from an ALSA PCM defined in a test-local
#     configuration (the `file` plugin's `infile` in front of a `null`
#     PCM): the same two decisions.
#  3. A file that is not audio is a usage error before the rig starts.
# Usage: live_speech_cli_test.sh DIRECTOR RIG
set -euo pipefail
director=$(realpath "$1")
rig=$(realpath "$2")
dir=$(mktemp -d "/tmp/director-live-speech-$$-XXXX")
trap 'rm -rf "$dir"' EXIT
# shellcheck source=speech_test_lib.sh
source "$(dirname "$(realpath "$0")")/speech_test_lib.sh"
cd "$dir"

espeak-ng -v en-us+klatt2 -s 165 -w a.wav "direct a bee"
espeak-ng -v en-us+klatt2 -s 165 -w b.wav "fly"
sox -n -r 16000 -c 1 -b 16 gap.wav trim 0 0.6
for f in a b; do sox "$f.wav" -r 16000 -c 1 -b 16 "${f}16.wav"; done
sox gap.wav a16.wav gap.wav b16.wav gap.wav gap.wav take.wav
sox take.wav -t raw -e signed-integer -b 16 -r 16000 -c 1 take.raw
start_direct=$(awk -v l="$(lead a16.wav)" 'BEGIN { printf "%.3f", 0.6 + l }')
start_fly=$(awk -v a="$(soxi -D a16.wav)" -v l="$(lead b16.wav)" 'BEGIN { printf "%.3f", 0.6 + a + 0.6 + l }')
seconds=$(awk -v t="$(soxi -D take.wav)" 'BEGIN { printf "%.1f", t + 0.5 }')
echo "'direct a bee' placed at $start_direct s, 'fly' at $start_fly s; live runs $seconds s after time 0"

fail() { echo "FAIL: $*"; echo "--- stdout"; cat out.txt; echo "--- stderr"; tail -20 err.txt; exit 1; }
check_decisions() {  # "direct a bee", then "fly" sent to the bee where it was said
  local direct fly
  direct=$(grep '"rule":"direct a bee"' out.txt | head -1) || true
  [[ -n "$direct" ]] || fail "no 'direct a bee' decision"
  fly=$(grep '"sent":\["fly 30 0.5 0.5 0.5 0.5"\]' out.txt | head -1) || true
  [[ -n "$fly" ]] || fail "no 'fly' sent to the bee"
  local apart
  apart=$(python3 -c 'import json,sys; a,b=(json.loads(x)["utterance"]["start"] for x in sys.argv[1:]); print(b-a)' \
    "$direct" "$fly")
  awk -v a="$apart" -v w="$start_direct" -v f="$start_fly" \
    'BEGIN { d = a - (f - w); if (d < 0) d = -d; exit !(d <= 0.35) }' ||
    fail "the utterances are $apart s apart, spoken $start_direct s and $start_fly s into the audio"
}
live() {
  "$director" live --rig "$rig" --emulate --motion idle --in-process --listen 127.0.0.1:0 \
    --seconds "$seconds" "$@" >out.txt 2>err.txt
}

# 1. A file on the wall clock.
live --speech take.wav || fail "exit $?"
check_decisions
grep -q "speech: hearing take.wav" err.txt || fail "no 'speech: hearing' line"
echo "ok: --speech FILE"

# 2. The microphone path: an ALSA PCM that reads take.raw.
file_pcm director_live_test "$dir/take.raw" >asound.conf
ALSA_CONFIG_PATH="$dir/asound.conf" live --mic director_live_test || fail "--mic exit $?"
check_decisions
echo "ok: --mic through ALSA's file plugin"

# 3. Not audio.
echo "not audio" >bad.wav
if live --speech bad.wav; then fail "a file that is not audio was accepted"; fi
grep -q -- "--speech" err.txt || fail "the error does not name --speech"
echo "ok: errors"
