# Shell helpers of the speech CLI tests (sourced): where speech starts in a
# generated clip, and an ALSA PCM that captures from a file.

# lead FILE: seconds of leading silence in a 16 kHz 16-bit mono file (what
# sox's silence effect trims: the bytes left after it, 32000 a second).
lead() {
  awk -v len="$(soxi -D "$1")" -v left="$(sox "$1" -t raw - silence 1 0.005 1% | wc -c)" \
    'BEGIN { printf "%.3f", len - left / 32000 }'
}

# file_pcm NAME RAW: an ALSA configuration (on stdout) defining the PCM
# NAME whose capture plays RAW (16 kHz mono s16le): the `file` plugin's
# `infile` in front of a `null` PCM, so the capture code runs without a
# sound card. Use it with ALSA_CONFIG_PATH.
file_pcm() {
  cat <<EOF
pcm.$1 {
  type file
  slave { pcm { type null } }
  file "/dev/null"
  infile "$2"
  format "raw"
}
EOF
}
