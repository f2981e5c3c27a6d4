#!/usr/bin/env python3
"""Check rcsph-post's VTK output with two independent readers: meshio (each frame_NNNN.vtu) and
pyvista (the series through its PVD reader).

Usage: read_pvd.py EXPECT.json

EXPECT.json:
  {"pvd": "RUN/vtk/series.pvd",
   "frames": [{"file": "RUN/vtk/frame_0000.vtu", "time": 0.0,
               "points": [[x, y, z], ...],
               "arrays": {"name": {"ncomp": 1|3|9, "values": [...flattened...], "atol": 0.0}, ...}},
              ...]}

For every frame, both readers must give the point count, exactly the expected set of point
array names, and values equal to the expected ones (within atol, 0 meaning bit-exact); the
series must list exactly the expected times. Exits 0 when all of it holds, 1 with a message
naming the file and the difference otherwise, 2 on bad usage.
"""
import json
import sys

import numpy as np


class Mismatch(Exception):
    pass


def check_array(where, name, got, spec, n):
    ncomp = spec["ncomp"]
    want = np.asarray(spec["values"], dtype=float).reshape(n, ncomp) if ncomp > 1 else np.asarray(spec["values"], dtype=float)
    got = np.asarray(got, dtype=float)
    if ncomp > 1:
        got = got.reshape(n, -1)
    if got.shape != want.shape:
        raise Mismatch(f"{where}: array {name!r} has shape {got.shape}, expected {want.shape}")
    atol = spec.get("atol", 0.0)
    diff = np.abs(got - want)
    if not np.all(diff <= atol):
        i = int(np.argmax(diff.reshape(n, -1).max(axis=1)))
        raise Mismatch(f"{where}: array {name!r} differs at point {i}: got {got[i]}, expected {want[i]} (atol {atol})")


def check_mesh(where, points, cells_ok, arrays, frame):
    want_points = np.asarray(frame["points"], dtype=float)
    n = len(want_points)
    if points.shape[0] != n:
        raise Mismatch(f"{where}: {points.shape[0]} points, expected {n}")
    if not np.array_equal(np.asarray(points, dtype=float), want_points):
        raise Mismatch(f"{where}: point coordinates differ from the frame's positions")
    if not cells_ok:
        raise Mismatch(f"{where}: expected {n} VERTEX cells, one per particle")
    names = set(arrays.keys())
    want_names = set(frame["arrays"].keys())
    if names != want_names:
        raise Mismatch(f"{where}: point arrays {sorted(names)}, expected {sorted(want_names)}")
    for name, spec in frame["arrays"].items():
        check_array(where, name, arrays[name], spec, n)


def check_meshio(frame):
    import meshio

    m = meshio.read(frame["file"])
    n = len(frame["points"])
    cells_ok = len(m.cells) == 1 and m.cells[0].type == "vertex" and len(m.cells[0].data) == n
    check_mesh(f"meshio {frame['file']}", m.points, cells_ok, m.point_data, frame)


def check_pyvista(pvd, frames):
    import pyvista as pv

    reader = pv.get_reader(pvd)
    if not isinstance(reader, pv.PVDReader):
        raise Mismatch(f"pyvista {pvd}: opened with {type(reader).__name__}, expected PVDReader")
    want_times = [f["time"] for f in frames]
    got_times = list(reader.time_values)
    if got_times != want_times:
        raise Mismatch(f"pyvista {pvd}: times {got_times}, expected {want_times}")
    for k, frame in enumerate(frames):
        reader.set_active_time_point(k)
        blocks = reader.read()
        if len(blocks) != 1:
            raise Mismatch(f"pyvista {pvd} at t={want_times[k]}: {len(blocks)} blocks, expected 1")
        grid = blocks[0]
        n = len(frame["points"])
        cells_ok = grid.n_cells == n and bool(np.all(grid.celltypes == pv.CellType.VERTEX))
        arrays = {name: grid.point_data[name] for name in grid.point_data.keys()}
        check_mesh(f"pyvista {pvd} at t={want_times[k]} ({frame['file']})", grid.points, cells_ok, arrays, frame)


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[1]) as f:
        expect = json.load(f)
    try:
        for frame in expect["frames"]:
            check_meshio(frame)
        check_pyvista(expect["pvd"], expect["frames"])
    except Mismatch as e:
        print(f"read_pvd.py: MISMATCH: {e}", file=sys.stderr)
        return 1
    narrays = len(expect["frames"][0]["arrays"]) if expect["frames"] else 0
    print(f"read_pvd.py: ok: {len(expect['frames'])} frames, {narrays} arrays each, checked with meshio and pyvista")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
