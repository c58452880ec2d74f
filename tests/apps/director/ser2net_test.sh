#!/usr/bin/env bash
# Devices on another machine: the drivers and the bench reach emulated
# devices through ser2net (Debian 12: 4.3.11) and RFC 2217, as they would
# reach a rack of serial ports.
#
#   flock:  driver ─ rfc2217 ─ ser2net ─ ser2net's RFC 2217 client ─ `emulate flock --link rfc2217-server`
#   others: driver ─ rfc2217 ─ ser2net ─ serialdev ─ pty ─ `emulate glove|eye --link pty:PATH`
#
# The flock goes through ser2net's own client side to our RFC 2217 server,
# so RTS reaches the emulated bird: its reset by RTS is tested over the
# network. A pty has no modem lines, so the others show ser2net serving a
# port as it serves a real one.
#
#   ser2net_test.sh DIRECTOR drivers WORKDIR           flock and glove `read` commands
#   ser2net_test.sh DIRECTOR bench WORKDIR SCENARIO    `bench --against-rig` on a rig behind ser2net
# SER2NET_CHARDELAY=true keeps ser2net's default character delay (for the
# latency figures of docs/performance.md; the tests turn it off).
set -u
director=$1 mode=$2 work=$3 scenario=${4:-}
rm -rf "$work" && mkdir -p "$work"
pids=""
declare -A emulator
cleanup() { for p in $pids; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT

# A process whose first stdout line says it is ready: start it, wait for
# that line on a FIFO (a blocking read with a deadline, no polling), and
# leave the line in $line.
start() {
  local name=$1; shift
  mkfifo "$work/$name.out"
  "$@" >"$work/$name.out" 2>"$work/$name.log" &
  pids="$pids $!"
  emulator[$name]=$!
  exec {fd}<"$work/$name.out"
  if ! read -r -t 10 line <&$fd; then
    echo "$name did not start: $*"; cat "$work/$name.log"; exit 1
  fi
}
# A loopback port nobody listens on (ser2net takes its accepter's port
# from its configuration).
free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }

yaml="$work/ser2net.yaml"
printf '%%YAML 1.1\n---\n' >"$yaml"
# connection NAME CONNECTOR: a telnet(rfc2217) accepter on a free port,
# left in ${port[NAME]}.
declare -A port
connection() {
  port[$1]=$(free_port)
  cat >>"$yaml" <<YAML
connection: &$1
  accepter: telnet(rfc2217),tcp,127.0.0.1,${port[$1]}
  connector: $2
  options:
    chardelay: ${SER2NET_CHARDELAY:-false}
YAML
}
# An emulated flock behind ser2net's RFC 2217 client.
flock_behind_ser2net() {
  start flock "$director" emulate flock --birds "${1:-4}" --link rfc2217-server:127.0.0.1:0
  local served=${line##* }  # "link 1 127.0.0.1:PORT"
  connection flock "telnet(rfc2217),tcp,${served%:*},${served##*:}"
}
# An emulated device on a pty that ser2net opens as a serial port.
pty_behind_ser2net() {
  local name=$1; shift
  start "$name" "$director" emulate "$@" --link "pty:$work/$name"
  connection "$name" "serialdev,$work/$name,115200n81,local"
}
start_ser2net() {
  # -n foreground, -r print "Ready" once the accepters listen, -u no UUCP locks.
  start ser2net ser2net -n -r -u -c "$yaml"
  [ "$line" = "Ready" ] || { echo "ser2net said '$line'"; exit 1; }
}

case $mode in
drivers)
  flock_behind_ser2net 2
  pty_behind_ser2net glove glove --hand right
  start_ser2net
  # Both at once. The flock: RTS reset over the network (RTS held 1 s, then
  # 1 s to boot, §8), init (1.5 s), streaming. The glove: its driver's init
  # sequence and stream through ser2net and a pty.
  "$director" --log-level info flock read --link "rfc2217:127.0.0.1:${port[flock]}" --birds 2 \
    --duration 5 >"$work/flock-read.out" 2>"$work/flock-read.log" &
  flock_read=$!
  "$director" --log-level warn glove read --link "rfc2217:127.0.0.1:${port[glove]}" --hand right \
    --duration 1.5 >"$work/glove-read.out" 2>"$work/glove-read.log"
  rc=$?
  samples=$(grep -cE "^[0-9.]+ glove right #[0-9]+ raw( [0-9]+){18}" "$work/glove-read.out")
  echo "glove read exited $rc with $samples samples"
  [ $rc -eq 0 ] && [ "$samples" -ge 50 ] || { cat "$work/glove-read.log"; exit 1; }
  wait $flock_read
  rc=$?
  samples=$(grep -c "^[0-9.]* bird [12] pos_in" "$work/flock-read.out")
  echo "flock read exited $rc with $samples samples"
  grep -q "hardware reset: RTS high" "$work/flock-read.log" ||
    { echo "no RTS reset over RFC 2217:"; cat "$work/flock-read.log"; exit 1; }
  [ $rc -eq 0 ] && [ "$samples" -ge 50 ] || { tail -20 "$work/flock-read.log"; exit 1; }
  # ... and the emulated bird came out of reset because RTS dropped (it
  # logs its counters when it ends; connecting raised RTS, as opening a
  # port does).
  kill -TERM "${emulator[flock]}"; wait "${emulator[flock]}" 2>/dev/null
  grep -q "RTS resets 1," "$work/flock.log" ||
    { echo "the emulated flock saw no RTS:"; cat "$work/flock.log"; exit 1; }
  ;;
bench)
  flock_behind_ser2net 4
  pty_behind_ser2net glove-left glove --hand left
  pty_behind_ser2net glove-right glove --hand right
  pty_behind_ser2net eye eye
  start_ser2net
  cat >"$work/rig.yaml" <<RIG
name: behind-ser2net
flock: {link: "rfc2217:127.0.0.1:${port[flock]}", birds: 4}
gloves:
  - {side: left, link: "rfc2217:127.0.0.1:${port[glove-left]}"}
  - {side: right, link: "rfc2217:127.0.0.1:${port[glove-right]}"}
eye: {link: "rfc2217:127.0.0.1:${port[eye]}", protocol: iscan}
RIG
  "$director" bench -q --against-rig "$work/rig.yaml" --report "$work/report" "$scenario"
  rc=$?
  echo "director bench exited $rc"
  [ $rc -le 1 ] || exit 1
  python3 "$(dirname "$0")/../../scenario/against_rig_report.py" "$work/report/report.json" \
    flock glove-left glove-right eye || exit 1
  ;;
*)
  echo "unknown mode $mode"; exit 2 ;;
esac
