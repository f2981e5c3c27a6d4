#!/usr/bin/env python3
"""Reads a VTU point cloud with meshio AND pyvista and checks it against expectations.

usage: read_vtu.py FILE.vtu EXPECT.json

EXPECT.json:
  {"points": {"count": N, "samples": {"INDEX": [x, y, z], ...}},
   "cells": N,                                   # VERTEX cells (optional)
   "arrays": {"NAME": {"components": 1 | 3, "kind": "i" | "f",
                       "sum": S,                 # optional, relative tolerance 1e-9
                       "samples": {"INDEX": value or [v0, v1, v2], ...}}}}

The array names must match exactly (no missing, no extra). Samples are compared to a
relative 1e-12 (the writer stores f64 and i32 exactly). Exit 0 when both readers agree with
every expectation, 1 with one line per mismatch otherwise, 2 on bad usage.
"""
import json
import sys

import numpy as np


def as_2d(a, comps):
    a = np.asarray(a)
    return a.reshape(len(a), comps) if a.ndim == 1 or a.shape[1:] != (comps,) else a


def check(reader, n_points, points, cells, arrays, expect, errors):
    def fail(msg):
        errors.append(f"{reader}: {msg}")

    want = expect["points"]["count"]
    if n_points != want:
        fail(f"point count {n_points}, expected {want}")
        return
    for idx, xyz in expect["points"].get("samples", {}).items():
        got = points[int(idx)]
        if not np.allclose(got, xyz, rtol=1e-12, atol=0.0):
            fail(f"point {idx} = {list(got)}, expected {xyz}")
    if "cells" in expect and cells != expect["cells"]:
        fail(f"{cells} vertex cells, expected {expect['cells']}")
    names = sorted(arrays)
    want_names = sorted(expect["arrays"])
    if names != want_names:
        fail(f"arrays {names}, expected {want_names}")
    for name, spec in expect["arrays"].items():
        if name not in arrays:
            continue
        comps = spec.get("components", 1)
        a = np.asarray(arrays[name])
        if a.size != want * comps:
            fail(f"array {name} has {a.size} values, expected {want} x {comps}")
            continue
        a = as_2d(a, comps)
        kind = spec.get("kind")
        if kind and a.dtype.kind != kind:
            fail(f"array {name} has dtype {a.dtype}, expected kind '{kind}'")
        if "sum" in spec and not np.isclose(a.sum(), spec["sum"], rtol=1e-9, atol=0.0):
            fail(f"array {name} sums to {a.sum()!r}, expected {spec['sum']!r}")
        for idx, v in spec.get("samples", {}).items():
            got = a[int(idx)]
            if not np.allclose(got, np.ravel([v]), rtol=1e-12, atol=0.0):
                fail(f"array {name}[{idx}] = {list(got)}, expected {v}")


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    path, expect_path = sys.argv[1], sys.argv[2]
    with open(expect_path) as f:
        expect = json.load(f)
    errors = []

    import meshio

    m = meshio.read(path)
    n_cells = sum(len(c.data) for c in m.cells if c.type == "vertex")
    check("meshio", len(m.points), m.points, n_cells, dict(m.point_data), expect, errors)

    import pyvista as pv

    g = pv.read(path)
    arrays = {name: np.asarray(g.point_data[name]) for name in g.point_data.keys()}
    check("pyvista", g.n_points, np.asarray(g.points), g.n_cells, arrays, expect, errors)

    for e in errors:
        print(e, file=sys.stderr)
    if not errors:
        print(f"{path}: meshio and pyvista read {expect['points']['count']} points and {len(expect['arrays'])} arrays as expected")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
