#!/bin/bash
# `director bench --against-rig` with "real devices": `director emulate`
# processes on ptys, named in a rig file as serial ports. Checks that the
# run completes, that the report is an against-rig report, that the checks
# needing a scripted subject are skipped and the others ran.
#   against_rig_test.sh DIRECTOR SCENARIO WORKDIR
set -u
director=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
pids=""
cleanup() { for p in $pids; do kill "$p" 2>/dev/null; done; }
trap cleanup EXIT
# Each emulator prints "link <device> <path>" on stdout once it serves: wait
# for that line on a FIFO (blocking read with a deadline, no polling).
start() {
  local name=$1; shift
  mkfifo "$work/$name.out"
  "$director" emulate "$@" >"$work/$name.out" 2>"$work/$name.log" &
  pids="$pids $!"
  exec {fd}<"$work/$name.out"
  if ! read -r -t 10 line <&$fd; then echo "emulator $name did not start"; cat "$work/$name.log"; exit 1; fi
  echo "$line"
}
start glove glove --hand left --link "pty:$work/glove-left"
start eye eye --link "pty:$work/eye"
cat >"$work/rig.yaml" <<RIG
name: emulated-as-real
gloves:
  - {side: left, link: "serial:$work/glove-left", sensors: 18, rate_hz: 85}
eye: {link: "serial:$work/eye", protocol: iscan, rate_hz: 60}
RIG
"$director" bench -q --against-rig "$work/rig.yaml" --report "$work/report" "$scenario"
rc=$?
echo "director bench exited $rc"
[ $rc -le 1 ] || exit 1
python3 "$(dirname "$0")/against_rig_report.py" "$work/report/report.json" glove-left eye
