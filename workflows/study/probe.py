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
  probe.py crushed RUN [DEPTH]     crushed particles: how many have a positive total volumetric
                                   strain (its median), how many lie in the bottom half of the
                                   section (DEPTH, default 0.25 m) and more than 0.2 m from
                                   mid-span, and the box and rows of their initial positions
  probe.py cap RUN SC DEPTH         concrete particles whose cap has yielded (compression damage
                                   D > 0, which starts there): how many, how many within 20 mm of
                                   the top face (initial z > DEPTH - 0.02), the largest D, and the
                                   largest mean pressure -I1/3 against the compressive strength SC
  probe.py overstrength RUN        concrete particles whose largest principal stress exceeds st:
                                   how many, how many cracked, the largest, their median damage
  probe.py bars RUN DX             along the first bottom bar from mid-span: the gap between the
                                   mid-span particle and its mirror ghost (in dx; half models),
                                   then the spacing to the next bar particle (in dx), sigma_xx of
                                   the cell and its plastic strain, every frame (pairing shows as
                                   alternating spacings, a bar parting at mid-span as the mirror gap)
  probe.py stretch VTU DX [BAND]   along the first bottom bar line from mid-span, in bands of BAND m
                                   (default 0.1): the bar's stretch along x (its particles'
                                   spacing less dx) beside its strain_xx (the integral of the
                                   SPH velocity gradient, which its stress follows) and plastic
                                   strain, and the concrete's strain_xx at the bar's level; then the line end's u_x against
                                   the strain's integral
  probe.py excess VTU DX [BAND] [DY DZ]
                                   along the first bottom bar line (or the line DY, DZ lattice steps
                                   beside it, concrete for DY or DZ not 0), in bands of BAND m
                                   (default 0.1) from mid-span: the pairs' excess, each pair's
                                   change of spacing along x less the mean strain_xx of its two
                                   particles times dx (mm), summed per band, and the band's
                                   largest single pair; the mid-span particle's u_x (the mirror
                                   plane's share), the line end's u_x and the strain's integral
  probe.py zigzag RUN DX [EVERY]   every EVERY-th frame (default 1): the rms over the first bottom
                                   bar line of the second difference of the displacement along it,
                                   u_k - (u_k-1 + u_k+1)/2, per axis (mm), and the same for the
                                   concrete line one dx below it: the particle-scale part of the
                                   motion, which an affine or smoothly bending line does not have;
                                   for the bar also the lag-1 correlation of those differences
                                   (-1: the period-2 mode, every other particle the other way;
                                   -2/3: uncorrelated noise)
  probe.py pairs RUN DX [ETA] [EPS] [FORM]
                                   the force that the SPH pair sums carry across the planes
                                   between particle columns (x < 0.25 m): the bottom's (z < 0.1 m)
                                   split into steel-steel, steel-concrete and concrete-concrete
                                   pairs, the total, and the moment about mid-depth; pair force
                                   m_a m_b (s_a + s_b)/(rho_a rho_b) grad W (FORM volume, the
                                   default) or m_a m_b (s_a/rho_a^2 + s_b/rho_b^2) grad W (FORM
                                   density), as `numerics.stress_form` has it; no viscosity;
                                   EPS > 0: with Monaghan's artificial stress of that epsilon
                                   (n = 4), as `model.artificial_stress` adds it
  probe.py column RUN DX           the mid-span particle column (initial x < DX) in 50 mm bands of
                                   initial height: concrete particles, how many eroded, how many
                                   with a tension damage above 0.5, mean sigma_xx (MPa)
  probe.py energies RUN T1,T2,...  RUN/history.csv's first row at or after each time (ms): the
                                   deflection relative to the support line and the support line's
                                   own (mm), and the energy columns (J, of the model as run)
  probe.py indentation RUN T1,T2,...
                                   RUN/history.csv's first row at or after each time (ms) and at
                                   the peak: the impactor's travel from its first position, the
                                   mid-span deflection (the soffit's, as the solver measures it),
                                   and their difference, which is how much the section under the
                                   impactor has shortened (local crushing and indentation, plus
                                   the section's elastic squeeze); then the dissipated energies
  probe.py fast VTU DX RHO [SPEED]
                                   particles faster than SPEED (m/s, default 5) in one frame: their
                                   initial position, speed, eroded / crushed flags, and their
                                   kinetic energy taking each as a concrete cell of mass RHO DX^3;
                                   then the frame's fastest speed (debris thrown out of a beam
                                   whose own particles move at most at the impactor's speed)
  probe.py line-share [ETA]        on a cubic lattice at h = ETA dx (default 1.3): the share of a
                                   particle's L_xx weight that its neighbours on the x axis carry
                                   (a bar one particle across: its own line's share)
  probe.py reaction RUN MS [FROM]  means of support_force_n (kN) over windows of MS ms from FROM ms
                                   (default 0) in RUN/history.csv, whole windows only, and the deflection at the end
  probe.py relative RUN DX [XS]    every frame: mean vertical displacement (mm, down positive) of the
                                   particles within DX of the soffit at mid-span (the solver's
                                   midspan_disp_m) and at the support line x = XS (default 1.0 m),
                                   and their difference,
                                   the deflection relative to the supports (a beam free to lift off
                                   its rollers rises as a whole after its rebound); histories
                                   written since 2026-12-23 (8fcca99) have it every row as
                                   relative_disp_m, this is for the runs before
  probe.py rows VTU                median largest principal strain (microstrain) of the concrete
                                   in the outer two particle rows of the soffit, the top face and
                                   the side faces (each without the edges) and along the soffit's
                                   and the top's edges (where they meet a side face), per 0.1 m
                                   from mid-span, in one frame
  probe.py timeline RUN T1,T2,...  a Markdown table of RUN/history.csv's first row at or after each
                                   time (ms): deflection, impactor velocity, support reaction (mean
                                   of the ms before, kN), cracked / crushed / eroded, largest energy
                                   error so far; then the peak and the last row
"""
import glob
import sys
import xml.etree.ElementTree as ET

import meshio
import numpy as np

BINS = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2]


def history(run):
    """RUN/history.csv as a structured array; a run still writing may end in a partial row, so
    only whole rows are read."""
    lines = open(run + "/history.csv").read().splitlines()
    lines = [l for l in lines if l.count(",") == lines[0].count(",")]
    return np.genfromtxt(lines, delimiter=",", names=True)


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
        if c.any():
            # Where they started: the box of their initial positions and their count per row.
            lo, hi = x0[c].min(axis=0), x0[c].max(axis=0)
            zs, n = np.unique(np.round(x0[c, 2], 4), return_counts=True)
            print("  initial x %.4f-%.4f y %.4f-%.4f z %.4f-%.4f m; per initial z: %s"
                  % (lo[0], hi[0], lo[1], hi[1], lo[2], hi[2],
                     ", ".join("%.4f: %d" % (z, k) for z, k in zip(zs, n))))


def cap(run, sc, depth):
    for name, x0, d in frames(run):
        conc = d["material"] == 0
        dc = d["damage_compression"].ravel()
        yielded = conc & (dc > 0)
        top = yielded & (x0[:, 2] > depth - 0.02)
        p = -np.trace(d["stress"].reshape(-1, 3, 3), axis1=1, axis2=2) / 3.0
        print(name, "cap yielded %d (top 20 mm %d), largest D %.2e, largest pressure %.2f sc"
              % (yielded.sum(), top.sum(), dc[conc].max(), p[conc].max() / sc))


def overstrength(run, st=3.16e6):
    for name, x0, d in frames(run):
        w = np.linalg.eigvalsh(d["stress"].reshape(-1, 3, 3))[:, 2]
        conc = d["material"] == 0
        over = conc & (w > 1.01 * st)
        med = np.median(d["damage_tension"][over]) if over.any() else 0.0
        print(name, "above st %d, cracked %d, largest %.2f MPa, median tension damage %.2f"
              % (over.sum(), (over & (d["cracked"] > 0)).sum(), w[conc].max() / 1e6, med))


def bottom_bar_line(x0, tag, dx):
    """The first bottom bar line: main-bar particles (tag 1) of the lowest row, at its first y,
    in the order of their initial x."""
    zb = x0[tag == 1, 2].min()
    steel = np.where((tag == 1) & (np.abs(x0[:, 2] - zb) < 0.3 * dx))[0]
    y = np.unique(np.round(x0[steel, 1], 4))[0]
    ids = steel[np.abs(x0[steel, 1] - y) < 1e-4]
    return ids[np.argsort(x0[ids, 0])], y, zb


def bars(run, dx, rows=14):
    for name, x0, d in frames(run):
        ids = bottom_bar_line(x0, d["tag"].ravel(), dx)[0]
        p = x0 + d["displacement"]
        gap = np.linalg.norm(np.diff(p[ids], axis=0), axis=1) / dx
        sxx = d["stress"].reshape(-1, 9)[ids, 0] / 1e6
        # The mid-span particle's gap to its mirror ghost across x = 0 (2 x / dx): where a bar
        # parts at the symmetry plane, none of the spacings between real particles shows it.
        mirror = 2.0 * p[ids[0], 0] / dx
        print(name, "mirror %.2f |" % mirror,
              " ".join("%.2f(%.0f,%.4f)" % (gap[k], sxx[k], d["plastic_strain"][ids[k]])
                       for k in range(min(rows, len(gap)))))


def stretch(vtu, dx, band=0.1):
    # A bar particle's stress follows `strain`, the time integral of sym(L) from the SPH
    # velocity gradient over all its neighbours (concrete ones included); the bar's own length
    # is the distance of its particles. This sets the two side by side along the first bottom
    # bar line (the lowest steel row, its first y), in bands of BAND m of initial x from mid-span.
    m = meshio.read(vtu)
    d = {k: np.asarray(v) for k, v in m.point_data.items()}
    x0 = m.points - d["displacement"]
    p = m.points
    tag = d["tag"].ravel()
    ids, y, zb = bottom_bar_line(x0, tag, dx)
    e = d["strain"].reshape(-1, 3, 3)[:, 0, 0]
    # The concrete at the bar's level (initial z within dx of the line's), for the same bands.
    level = (tag == 0) & (np.abs(x0[:, 2] - zb) < dx)
    pe = d["plastic_strain"].ravel()
    stretch_x = np.diff(p[ids, 0]) / dx - 1.0
    print("bar line y %.4f z %.4f, %d particles; mid-span particle's gap to its mirror ghost %.3f dx"
          % (y, zb, len(ids), 2.0 * p[ids[0], 0] / dx))
    step = max(1, int(round(band / dx)))
    for b in range(0, len(stretch_x), step):
        s = slice(b, b + step)
        lo, hi = x0[ids[b], 0], x0[ids[min(b + step, len(ids) - 1)], 0]
        band_c = level & (x0[:, 0] >= lo) & (x0[:, 0] < hi)
        print("  x0 %.2f-%.2f m: stretch along x %+.4f, strain_xx %+.4f, plastic strain %.4f;"
              " concrete at its level strain_xx %+.4f" % (lo, hi, stretch_x[s].mean(),
                                                         e[ids[s]].mean(), pe[ids[s]].mean(),
                                                         e[band_c].mean()))
    print("  u_x of the line's last particle %.2f mm; integral of strain_xx along the line %.2f mm"
          % (1e3 * (p[ids[-1], 0] - x0[ids[-1], 0]), 1e3 * dx * e[ids].sum()))


def line_ids(x0, tag, dx, dy=0, dz=0):
    """The particles of the lattice line DY, DZ steps from the first bottom bar line (that line
    itself for 0, 0), in the order of their initial x."""
    ids, y, zb = bottom_bar_line(x0, tag, dx)
    if dy == 0 and dz == 0:
        return ids
    on = (np.abs(x0[:, 1] - (y + dy * dx)) < 0.3 * dx) & (np.abs(x0[:, 2] - (zb + dz * dx)) < 0.3 * dx)
    ids = np.where(on)[0]
    return ids[np.argsort(x0[ids, 0])]


def excess(vtu, dx, band=0.1, dy=0, dz=0):
    # The line's length is the mid-span particle's x, plus the sum of its pairs' spacings; each
    # spacing changes by the pair's strain (the mean of its two particles' strain_xx times dx) and
    # by an excess that no particle's strain shows. The end's u_x is the sum of the three.
    m = meshio.read(vtu)
    d = {k: np.asarray(v) for k, v in m.point_data.items()}
    p = m.points
    x0 = p - d["displacement"]
    tag = d["tag"].ravel()
    ids = line_ids(x0, tag, dx, int(dy), int(dz))
    e = d["strain"].reshape(-1, 9)[ids, 0]
    ex = np.diff(p[ids, 0]) - dx - 0.5 * (e[:-1] + e[1:]) * dx
    print("line y %.4f z %.4f (tags %s), %d particles: mid-span particle u_x %+.2f mm, end u_x"
          " %.2f mm, integral of strain_xx %.2f mm, pairs' excess %+.2f mm"
          % (x0[ids[0], 1], x0[ids[0], 2], ",".join(map(str, np.unique(tag[ids]))), len(ids),
             1e3 * (p[ids[0], 0] - x0[ids[0], 0]), 1e3 * (p[ids[-1], 0] - x0[ids[-1], 0]),
             1e3 * dx * e.sum(), 1e3 * ex.sum()))
    step = max(1, int(round(band / dx)))
    for b in range(0, len(ex), step):
        s = ex[b:b + step]
        k = int(np.argmax(np.abs(s)))
        print("  x0 %.2f m: excess %+.2f mm, largest pair %+.2f mm at x0 %.3f m"
              % (x0[ids[b], 0], 1e3 * s.sum(), 1e3 * s[k], x0[ids[b + k], 0]))


def zigzag(run, dx, every=1):
    # The lag-1 correlation of the bar's second differences tells the pattern: -1 for the
    # period-2 mode (every other particle displaced the other way, which the SPH gradient of each
    # particle does not see: its two nearest neighbours cancel), -2/3 for uncorrelated noise.
    rms = lambda a: 1e3 * np.sqrt((a ** 2).mean(axis=0))
    corr = lambda a: [np.corrcoef(a[:-1, k], a[1:, k])[0, 1] for k in range(3)]
    for k, (name, x0, d) in enumerate(frames(run)):
        if k % every:
            continue
        u = np.asarray(d["displacement"])
        tag = np.asarray(d["tag"]).ravel()
        sec = []
        for ids in (line_ids(x0, tag, dx), line_ids(x0, tag, dx, 0, -1)):
            ul = u[ids]
            sec.append(ul[1:-1] - 0.5 * (ul[:-2] + ul[2:]))
        c = corr(sec[0]) if np.abs(sec[0]).max() > 0 else [np.nan] * 3
        print(name, "bar x y z %.3f %.3f %.3f mm (lag-1 correlation %.2f %.2f %.2f)"
              " | concrete below %.3f %.3f %.3f mm" % (*rms(sec[0]), *c, *rms(sec[1])))


def kernel(r, h):
    q = r / h
    w = np.where(q < 1, 2 / 3 - q * q + 0.5 * q ** 3, np.where(q < 2, (2 - q) ** 3 / 6, 0.0))
    return 3 / (2 * np.pi * h ** 3) * w


def kernel_grad_factor(r, h):
    """(dW/dr) / r of `kernel`: grad_a W_ab = kernel_grad_factor(r, h) (x_a - x_b)."""
    q = r / h
    dq = np.where(q < 1, -2 * q + 1.5 * q * q, np.where(q < 2, -0.5 * (2 - q) ** 2, 0.0))
    return 3 / (2 * np.pi) / h ** 4 * dq / np.maximum(r, 1e-12)


def line_share(eta):
    # On a cubic lattice, the share of the xx weight sum_b V_b (x_b - x_a)_x dW/dx_a (which is 1
    # for the full support) that the neighbours on the x axis through a carry: how much of a
    # one-particle bar's L_xx is its own line's, the rest being its surroundings'.
    n = int(np.ceil(2 * eta))
    g = np.arange(-n, n + 1, dtype=float)
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    r = np.sqrt(x * x + y * y + z * z)
    c = -x * kernel_grad_factor(r, eta) * x  # x_b - x_a = x, dW/dx_a = f (x_a - x_b)_x = -f x
    c[n, n, n] = 0.0
    on_line = c[:, n, n].sum()
    print("eta %.2f: sum over the lattice %.4f, on the x axis %.4f, share %.3f"
          % (eta, c.sum(), on_line, on_line / c.sum()))


def artificial(stress, rho, eps):
    """Monaghan's R_a = Q diag(-eps s_i / rho^2 for tensile s_i) Q^T, per particle."""
    s = stress.reshape(-1, 3, 3)
    w, q = np.linalg.eigh(s)
    r = np.where(w > 0, -eps * w / (rho ** 2)[:, None], 0.0)
    return np.einsum("nij,nj,nkj->nik", q, r, q)


def pairs(run, dx, eta=1.3, eps=0.0, form="volume", depth=0.25):
    h = eta * dx
    first = glob.glob(run + "/vtk/frame_0000.vtu")
    if not first:
        sys.exit("pairs needs frame 0 for the masses: rcsph-post RUN --frames all (or 0,...)")
    # The initial density times the cell volume.
    mass = meshio.read(first[0]).point_data["density"] * dx ** 3

    for name, x0, d in frames(run):
        p = x0 + d["displacement"]
        a = d["stress"].reshape(-1, 3, 3) / (d["density"] ** 2)[:, None, None]
        sr = d["stress"].reshape(-1, 3, 3) / d["density"][:, None, None]
        ir = 1.0 / d["density"]
        art = artificial(d["stress"], d["density"], eps) if eps > 0 else None
        tag = d["tag"].ravel()
        live = d["eroded"].ravel() == 0
        cols = np.unique(np.round(x0[:, 0], 5))
        cols = cols[cols >= 0]
        out = []
        for k in range(len(cols) - 1):
            xc = 0.5 * (cols[k] + cols[k + 1])
            if xc > 0.25:
                break
            left = np.where((x0[:, 0] < xc) & (x0[:, 0] > xc - 2.5 * h) & live)[0]
            right = np.where((x0[:, 0] > xc) & (x0[:, 0] < xc + 2.5 * h) & live)[0]
            rab = p[left][:, None, :] - p[right][None, :, :]
            r = np.linalg.norm(rab, axis=2)
            g = kernel_grad_factor(r, h)[:, :, None] * rab
            if form == "volume":
                pair = (sr[left][:, None] * ir[right][None, :, None, None]
                        + sr[right][None, :] * ir[left][:, None, None, None])
            else:
                pair = a[left][:, None] + a[right][None, :]
            if eps > 0:
                fn = (kernel(r, h) / kernel(dx, h)) ** 4
                pair = pair + (art[left][:, None] + art[right][None, :]) * fn[:, :, None, None]
            f = np.einsum("ijab,ijb->ija", pair, g)
            fx = (mass[left][:, None] * mass[right][None, :]) * f[:, :, 0]
            zm = 0.5 * (p[left][:, None, 2] + p[right][None, :, 2])
            s_l, s_r = tag[left][:, None] == 1, tag[right][None, :] == 1
            bottom = zm < 0.1
            kinds = [s_l & s_r, s_l ^ s_r, ~s_l & ~s_r]
            out.append("x=%.1f mm: bottom %s kN, total %.1f kN, M %.2f kN m" % (
                xc * 1e3, "/".join("%.1f" % (fx[kd & bottom].sum() / 1e3) for kd in kinds),
                fx.sum() / 1e3, np.sum(fx * (zm - 0.5 * depth)) / 1e3))
        print(name, " | ".join(out))


def column(run, dx, depth=0.25, band=0.05):
    for name, x0, d in frames(run):
        concrete = (d["material"].ravel() == 0) & (x0[:, 0] < dx)
        sxx = d["stress"].reshape(-1, 3, 3)[:, 0, 0]
        eroded = d["eroded"].ravel() > 0
        cracked = d["damage_tension"].reshape(len(sxx), -1).max(axis=1) > 0.5
        out = []
        for lo in np.arange(0.0, depth - 1e-9, band):
            s = concrete & (x0[:, 2] >= lo) & (x0[:, 2] < lo + band)
            out.append("%.0f-%.0f mm: %d, eroded %d, d>0.5 %d, sxx %.1f" % (
                lo * 1e3, (lo + band) * 1e3, s.sum(), (s & eroded).sum(), (s & cracked).sum(),
                sxx[s].mean() / 1e6 if s.any() else 0.0))
        print(name, " | ".join(out))


def timeline(run, times):
    h = history(run)
    t = h["time_s"] * 1e3
    cols = {"t (ms)": [], "mid-span deflection (mm)": [], "impactor velocity (m/s)": [],
            "support reaction, mean of the ms before (kN)": [], "cracked / crushed / eroded": [],
            "largest energy error so far": []}
    for T in times:
        i = np.searchsorted(t, T - 1e-9)
        if i >= len(t):
            break
        w = (t > T - 1) & (t <= T + 1e-9)
        for k, v in zip(cols, ["%g" % T, "%.2f" % (1e3 * h["midspan_disp_m"][i]),
                               "%.2f" % h["impactor_vel_mps"][i],
                               "%.1f" % (h["support_force_n"][w].mean() / 1e3),
                               "%d / %d / %d" % (h["cracked"][i], h["crushed"][i], h["eroded"][i]),
                               "%.1e" % abs(h["energy_error"][:i + 1]).max()]):
            cols[k].append(v)
    for n, (k, v) in enumerate(cols.items()):
        print("| " + k + " | " + " | ".join(v) + " |")
        if n == 0:
            print("|---" * (len(v) + 1) + "|")
    d = h["midspan_disp_m"]
    k = d.argmax()
    print("peak %.3f mm at %.3f ms; last row %.3f ms %.3f mm" % (1e3 * d[k], t[k], t[-1], 1e3 * d[-1]))


def relative(run, dx, x_support=1.0):
    # The solver's mid-span set (run/setup.rs: within dx of the soffit at mid-span, eroded or
    # not), so the first column is history.csv's midspan_disp_m at the frame's time; the same
    # disc round the support line's soffit gives the beam's rise there.
    pvd = ET.parse(run + "/vtk/series.pvd").getroot().iter("DataSet")
    times = {d.get("file"): float(d.get("timestep")) for d in pvd}
    for name, x0, d in frames(run):
        u = d["displacement"]
        mid = np.hypot(x0[:, 0], x0[:, 2]) <= dx
        sup = np.hypot(x0[:, 0] - x_support, x0[:, 2]) <= dx
        um, us = -1e3 * u[mid, 2].mean(), -1e3 * u[sup, 2].mean()
        print("%7.2f ms  mid-span %7.2f mm  support line %6.2f mm  relative %7.2f mm"
              % (1e3 * times[name], um, us, um - us))


def rows(vtu):
    m = meshio.read(vtu)
    d = m.point_data
    x0 = m.points - d["displacement"]
    e, c = d["max_principal_strain"], d["material"] == 0
    zs, ys = np.unique(np.round(x0[c, 2], 6)), np.unique(np.round(np.abs(x0[c, 1]), 6))
    near = lambda a, v: np.isclose(a, v, atol=1e-6)
    z, y = x0[:, 2], np.abs(x0[:, 1])
    side, side1 = near(y, ys[-1]), near(y, ys[-2])
    bot, bot1, top, top1 = (near(z, zs[k]) for k in (0, 1, -1, -2))
    inner = ~side
    layers = {"soffit": bot & inner, "soffit+1": bot1 & inner, "top": top & inner,
              "top-1": top1 & inner, "side": side & ~bot & ~top, "side-1": side1 & ~bot & ~top,
              "soffit edge": bot & side, "top edge": top & side}
    print("x from (m) " + " ".join("%11s" % k for k in layers))
    for a in np.arange(0.0, x0[c, 0].max(), 0.1):
        s = c & (x0[:, 0] >= a) & (x0[:, 0] < a + 0.1)
        print("%10.1f " % a + " ".join(
            "%11.0f" % (1e6 * np.median(e[s & r])) if (s & r).any() else "%11s" % "-"
            for r in layers.values()))


def energies(run, times):
    h = history(run)
    t = h["time_s"] * 1e3
    print("t_ms relative_mm support_line_mm artificial_stress_j viscous_j "
          "material_dissipation_j internal_j kinetic_j input_j")
    for T in times:
        i = np.searchsorted(t, T - 1e-9)
        if i >= len(t):
            break
        print("%g %.2f %.2f %.1f %.1f %.1f %.1f %.1f %.1f" % (
            T, 1e3 * h["relative_disp_m"][i], 1e3 * h["support_line_disp_m"][i],
            *(h[k][i] for k in ("artificial_stress_j", "viscous_j", "material_dissipation_j",
                                "internal_j", "kinetic_j", "input_j"))))


def indentation(run, times):
    # The impactor starts on the top face (impactor_pos_m of row 0), so its travel less the
    # soffit's deflection is the section's shortening under it: what goes into the contact
    # zone rather than into bending.
    h = history(run)
    t = h["time_s"] * 1e3
    travel = 1e3 * (h["impactor_pos_m"][0] - h["impactor_pos_m"])
    d = 1e3 * h["midspan_disp_m"]
    rows = [np.searchsorted(t, T - 1e-9) for T in times]
    rows = [i for i in rows if i < len(t)] + [int(d.argmax())]
    print("t_ms travel_mm deflection_mm shortening_mm viscous_j material_dissipation_j "
          "crushed eroded")
    for i in rows:
        print("%.2f %.2f %.2f %.2f %.1f %.1f %d %d" % (
            t[i], travel[i], d[i], travel[i] - d[i], h["viscous_j"][i],
            h["material_dissipation_j"][i], h["crushed"][i], h["eroded"][i]))
    print("(last row the peak deflection)")


def fast(vtu, dx, rho, speed=5.0):
    m = meshio.read(vtu)
    d = m.point_data
    x0 = m.points - d["displacement"]
    v = np.linalg.norm(d["velocity"], axis=1)
    sel = np.flatnonzero(v > speed)
    for i in sel:
        print("initial (%.4f, %.4f, %.4f) m  %.2f m/s  eroded %d  crushed %d" % (
            *x0[i], v[i], d["eroded"][i], d["crushed"][i]))
    ke = 0.5 * rho * dx ** 3 * (v[sel] ** 2).sum()
    print("%d faster than %g m/s, kinetic energy %.3f J; fastest particle %.2f m/s" % (
        len(sel), speed, ke, v.max()))


def reaction(run, window_ms, from_ms=0.0):
    h = history(run)
    t, f = h["time_s"] * 1e3, h["support_force_n"] / 1e3
    out = []
    lo = from_ms
    while lo + window_ms <= t[-1] + 1e-6:  # whole windows only
        s = (t >= lo) & (t < lo + window_ms)
        out.append("%g-%g ms %.1f" % (lo, lo + window_ms, f[s].mean()))
        lo += window_ms
    print("support reaction (kN):", ", ".join(out))
    print("at %.3f ms: %.2f mm, impactor %.3f m/s" % (
        t[-1], h["midspan_disp_m"][-1] * 1e3, h["impactor_vel_mps"][-1]))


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
        crushed(args[0], *map(float, args[1:2]))
    elif cmd == "overstrength":
        overstrength(args[0])
    elif cmd == "cap":
        cap(args[0], float(args[1]), float(args[2]))
    elif cmd == "bars":
        bars(args[0], float(args[1]))
    elif cmd == "stretch":
        stretch(args[0], *map(float, args[1:3]))
    elif cmd == "excess":
        excess(args[0], *map(float, args[1:5]))
    elif cmd == "zigzag":
        zigzag(args[0], float(args[1]), *map(int, args[2:3]))
    elif cmd == "column":
        column(args[0], float(args[1]))
    elif cmd == "timeline":
        timeline(args[0], [float(x) for x in args[1].split(",")])
    elif cmd == "relative":
        relative(args[0], float(args[1]), *map(float, args[2:]))
    elif cmd == "rows":
        rows(args[0])
    elif cmd == "energies":
        energies(args[0], [float(x) for x in args[1].split(",")])
    elif cmd == "indentation":
        indentation(args[0], [float(x) for x in args[1].split(",")])
    elif cmd == "fast":
        fast(args[0], *map(float, args[1:4]))
    elif cmd == "line-share":
        line_share(float(args[0]) if args else 1.3)
    elif cmd == "reaction":
        reaction(args[0], *map(float, args[1:3]))
    elif cmd == "pairs":
        pairs(args[0], float(args[1]), *map(float, args[2:4]), *args[4:5])
    else:
        sys.exit(__doc__)
