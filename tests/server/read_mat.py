#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Reads a MAT file written by `director convert --format mat` with SciPy's
loadmat (an independent reader) and prints what it found as JSON: each
variable's class and shape, each part struct's names, units, values and
stale flags, and the info struct's fields."""
import json
import math
import sys

import scipy.io


def clean(x):
    return None if isinstance(x, float) and math.isnan(x) else x


def main(path):
    mat = scipy.io.loadmat(path, squeeze_me=False, struct_as_record=True)
    out = {"variables": sorted(k for k in mat if not k.startswith("__"))}
    out["header"] = mat["__header__"].decode("ascii", "replace")
    time = mat["time"]
    out["time"] = {"shape": list(time.shape), "values": [float(v) for v in time[:, 0]]}
    parts = {}
    for name in out["variables"]:
        if name in ("time", "info"):
            continue
        s = mat[name]
        assert s.shape == (1, 1), (name, s.shape)
        fields = s.dtype.names
        values = s["values"][0, 0]
        names = s["names"][0, 0]
        units = s["units"][0, 0]
        parts[name] = {
            "fields": list(fields),
            "shape": list(values.shape),
            "dtype": str(values.dtype),
            "names": [str(n[0]) for n in names[0]],
            "units": [str(u[0]) for u in units[0]],
            "values": [[clean(float(v)) for v in row] for row in values],
            "stale": [float(v) for v in s["stale"][0, 0][:, 0]],
        }
    out["parts"] = parts
    info = mat["info"]
    out["info"] = {f: str(info[f][0, 0][0]) if info[f][0, 0].size else "" for f in info.dtype.names}
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main(sys.argv[1])
