#!/bin/sh
# SPDX-License-Identifier: MIT
# Before/after latency on one machine in one hour: runs the same real-time
# scenario with two builds of Director, one after the other, and prints the
# latency stage table (p50 / p99 in ms) per device and stage side by side,
# with each run's CPU (report.json `wall`).
#
#   bench/latency/compare.sh BASE_BUILD NEW_BUILD [SCENARIO]
#
# BASE_BUILD, NEW_BUILD: build directories (each holds bin/director and a
# CMakeCache.txt naming its source tree). SCENARIO: a scenario name under
# each source tree's scenarios/ (default: default), so each build runs its
# own version of it with its own default rig: the base its fixed 100 Hz
# cycle, the new one its update on sample. Reports go to
# ${TMPDIR:-/tmp}/director-latency-compare/{base,new}/.
#
# Take figures only on a quiet machine (load < 1, nothing else running).
set -eu
if [ $# -lt 2 ]; then
  sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
base=$(cd "$1" && pwd)
new=$(cd "$2" && pwd)
scenario=${3:-default}
out=${TMPDIR:-/tmp}/director-latency-compare
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"

source_of() {
  sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$1/CMakeCache.txt"
}

for which in base new; do
  if [ "$which" = base ]; then build=$base; else build=$new; fi
  src=$(source_of "$build")
  rm -rf "$out/$which"
  mkdir -p "$out/$which"
  echo "$which: $build/bin/director bench $src/scenarios/$scenario.yaml --realtime"
  # A failed assertion still leaves a report; the figures are what we want.
  "$build/bin/director" bench "$src/scenarios/$scenario.yaml" --realtime -q \
    --report "$out/$which" >"$out/$which/stdout.txt" 2>&1 || true
  [ -f "$out/$which/report.json" ] || { cat "$out/$which/stdout.txt"; exit 1; }
done

python3 - "$out/base/report.json" "$out/new/report.json" <<'PY'
import json, sys
base, new = (json.load(open(p)) for p in sys.argv[1:3])
def stages(r):
    return {(s["device"], s["stage"]): s for s in r["latency"]}
b, n = stages(base), stages(new)
keys = list(b) + [k for k in n if k not in b]
skip = {"interval"}
def cell(s, q):
    return "-" if s is None or not s["ms"]["count"] else "%.3f" % s["ms"][q]
print()
print("| device | stage | base p50 | base p99 | new p50 | new p99 | new n |")
print("| --- | --- | ---: | ---: | ---: | ---: | ---: |")
for k in keys:
    if k[1] in skip:
        continue
    sb, sn = b.get(k), n.get(k)
    print("| %s | %s | %s | %s | %s | %s | %s |" % (k[0], k[1], cell(sb, "p50"), cell(sb, "p99"),
          cell(sn, "p50"), cell(sn, "p99"), sn["ms"]["count"] if sn else "-"))
print()
for name, r in (("base", base), ("new", new)):
    w = r["wall"]
    procs = w.get("processes") or [{"name": "director bench", "percent_of_one_core":
                                    100.0 * w["cpu_seconds"] / w["seconds"] if w["seconds"] else 0}]
    for p in procs:
        print("%s CPU: %s: %.1f %% of one core (%.1f s wall)" % (name, p["name"], p["percent_of_one_core"], w["seconds"]))
PY
