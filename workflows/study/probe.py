#!/usr/bin/env python3
"""Frame probes behind the numbers of docs/validation.md, "Why the finer beam runs away".

Reads the VTU frames that `rcsph-post RUN --frames ...` writes (RUN/vtk/frame_*.vtu) with meshio;
run it with the venv that `make test` builds (.venv/bin/python). Beam axes of METHOD.md 0, the
K2000 section (150 x 250 mm) unless given.

  probe.py yielded RUN             share of concrete particles yielded / with tension damage > 0.5,
                                   per 0.2 m of the half span, every frame
  probe.py principal RUN           largest principal stress (MPa) and share above st, per 0.2 m
  probe.py section RUN DX          sigma_xx dA of the mid-span particle column: force and moment
                                   of the concrete and of the steel cells, and the bars' stress
  probe.py side-uz VTU DX X0       vertical displacement (mm) of the side-face row from x = X0
                                   (E eroded, C crushed)
  probe.py crushed RUN             crushed particles: how many have a positive total volumetric
                                   strain (its median), how many lie in the bottom half of the
                                   section and more than 0.2 m from mid-span
  probe.py overstrength RUN        concrete particles whose largest principal stress exceeds st:
                                   how many, how many cracked, the largest, their median damage
"""
import glob
import sys

import meshio
import numpy as np

BINS = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2]


def frames(run):
    for f in sorted(glob.glob(run + "/vtk/frame_*.vtu")):
        m = meshio.read(f)
        d = m.point_data
        yield f.split("/")[-1], m.points - d["displacement"], d


def per_bin(x, sel, value):
    out = []
    for a, b in zip(BINS, BINS[1:]):
        s = sel & (x >= a) & (x < b)
        out.append(value(s))
    return out


def yielded(run):
    for name, x0, d in frames(run):
        c = d["material"] == 0
        ps, dt = d["plastic_strain"], d["damage_tension"]
        fy = per_bin(x0[:, 0], c, lambda s: (ps[s] > 0).mean() if s.any() else 0.0)
        fd = per_bin(x0[:, 0], c, lambda s: (dt[s] > 0.5).mean() if s.any() else 0.0)
        print(name, "yielded", " ".join("%.2f" % v for v in fy), "| d>0.5", " ".join("%.2f" % v for v in fd))


def principal(run, st=3.16e6):
    for name, x0, d in frames(run):
        c = d["material"] == 0
        w = np.linalg.eigvalsh(d["stress"].reshape(-1, 3, 3))[:, 2]
        out = per_bin(x0[:, 0], c, lambda s: "%5.1f/%4.2f" % (w[s].max() / 1e6, (w[s] > st).mean()))
        print(name, "max principal MPa / share > st:", " ".join(out))


def section(run, dx, depth=0.25):
    for name, x0, d in frames(run):
        sxx = d["stress"].reshape(-1, 3, 3)[:, 0, 0]
        col = x0[:, 0] < dx
        arm = x0[:, 2] - 0.5 * depth
        out = []
        for label, sel in [("concrete", col & (d["material"] == 0)), ("steel cells", col & (d["material"] > 0))]:
            f = (sxx[sel] * dx * dx).sum()
            m = (sxx[sel] * dx * dx * arm[sel]).sum()
            out.append("%s F %.0f kN M %.1f kN m" % (label, f / 1e3, m / 1e3))
        print(name, ", ".join(out))


def side_uz(vtu, dx, x_lo, length=1.2, depth=0.25):
    m = meshio.read(vtu)
    d = m.point_data
    u = d["displacement"]
    x0 = m.points - u
    face = np.abs(x0[:, 1] - x0[:, 1].min()) < 0.6 * dx
    for iz in range(int(round(depth / dx)) - 1, -1, -1):
        row = []
        for ix in range(int(round((length - x_lo) / dx))):
            s = face & (np.abs(x0[:, 0] - (x_lo + (ix + 0.5) * dx)) < 0.5 * dx) & (np.abs(x0[:, 2] - (iz + 0.5) * dx) < 0.5 * dx)
            if not s.any():
                row.append("   .")
                continue
            i = np.where(s)[0][0]
            tag = "E" if d["eroded"][i] else ("C" if d["crushed"][i] else " ")
            row.append("%3.0f%s" % (u[i, 2] * 1e3, tag))
        print("".join(row))


def crushed(run, depth=0.25):
    for name, x0, d in frames(run):
        c = d["crushed"] > 0
        ev = np.trace(d["strain"].reshape(-1, 3, 3), axis1=1, axis2=2)
        med = np.median(ev[c]) if c.any() else 0.0
        print(name, "crushed %d, with tr(eps) > 0 %d (median %+.3f), bottom half %d, x > 0.2 m %d"
              % (c.sum(), (c & (ev > 0)).sum(), med, (c & (x0[:, 2] < 0.5 * depth)).sum(), (c & (x0[:, 0] > 0.2)).sum()))


def overstrength(run, st=3.16e6):
    for name, x0, d in frames(run):
        w = np.linalg.eigvalsh(d["stress"].reshape(-1, 3, 3))[:, 2]
        conc = d["material"] == 0
        over = conc & (w > 1.01 * st)
        med = np.median(d["damage_tension"][over]) if over.any() else 0.0
        print(name, "above st %d, cracked %d, largest %.2f MPa, median tension damage %.2f"
              % (over.sum(), (over & (d["cracked"] > 0)).sum(), w[conc].max() / 1e6, med))


if __name__ == "__main__":
    cmd, args = sys.argv[1], sys.argv[2:]
    if cmd == "yielded":
        yielded(args[0])
    elif cmd == "principal":
        principal(args[0])
    elif cmd == "section":
        section(args[0], float(args[1]))
    elif cmd == "side-uz":
        side_uz(args[0], float(args[1]), float(args[2]))
    elif cmd == "crushed":
        crushed(args[0])
    elif cmd == "overstrength":
        overstrength(args[0])
    else:
        sys.exit(__doc__)
