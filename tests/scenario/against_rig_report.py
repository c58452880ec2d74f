#!/usr/bin/env python3
"""Checks the report of a `director bench --against-rig` run.

    against_rig_report.py REPORT_JSON DEVICE...

The report must be an against-rig report whose devices are exactly DEVICE...
in that order, every one of which delivered records and had its rate
checked, with the checks that need a scripted subject (angles) skipped."""
import json
import sys

report, devices = sys.argv[1], sys.argv[2:]
j = json.load(open(report))
assert j["mode"] == "against-rig", j["mode"]
assert [d["name"] for d in j["devices"]] == devices, [d["name"] for d in j["devices"]]
received = {d["name"]: d["received"] for d in j["devices"]}
assert all(n > 0 for n in received.values()), f"a device delivered nothing: {received}"
names = {c["name"]: c for c in j["assertions"]}
assert names["angles"]["skipped"], "angles should be skipped against a rig"
for device in devices:
    assert not names["rate " + device]["skipped"], f"rate {device} was skipped"
print("against-rig report ok:", received,
      {k: ("skip" if c["skipped"] else c["pass"]) for k, c in names.items()})
