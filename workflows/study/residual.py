#!/usr/bin/env python3
"""The table of `make -C workflows/study residual` (docs/validation.md, "What the residual
deflection tracks"): for each finished case OUT/residual_NAME/run, the peak mid-span deflection,
the residual relative to the supports (mean of `relative_disp_m` from 54 ms to the end), Kishi's
D1 `0.42 E / P_us` for the case's bar yield stress and impact energy (the full beam's; P_us of
the assumed section of docs/validation.md, "Estimates"), their ratio, `E / (P_us residual)`
(Kishi: 1 / 0.42 = 2.38), the mean support reaction from 10 ms to the peak and the artificial
stress's work. Each case's bar yield stress, impactor mass and speed are read from the scene
its run was made from (`rcsph-solve scene` on the run's first checkpoint).

  residual.py OUT [RCSPH_SOLVE]     (default: the workspace's target/release/rcsph-solve)
"""
import csv
import glob
import math
import os
import subprocess
import sys
import tomllib

# 2 D13 bottom bars, f'c 31.68 MPa, b 150 mm, d 210 mm, span 2000 mm (docs/validation.md).
AS = 2 * math.pi / 4 * 13**2
FC, B, D, L = 31.68, 150.0, 210.0, 2000.0
# name, what differs
CASES = [
    ("base", "the scene (fy 366 MPa, 4.4 m/s)"),
    ("fy1.25", "fy x 1.25"),
    ("fy1.5", "fy x 1.5"),
    ("v3.11", "half the energy"),
    ("v2.2", "a quarter of the energy"),
    ("cs40.4_5", "Cowper-Symonds steel, C 40.4 /s, P 5 (P_us static)"),
    ("steel", "the D13 bars steel alone (as at 16.7 mm and finer)"),
    ("steel_line", "steel alone, straining along their own line (bar_strain line)"),
    ("dx16.7_base", "the scene at 16.7 mm"),
    ("dx16.7_cs40.4_5", "Cowper-Symonds steel at 16.7 mm"),
    ("dx16.7_line", "bars straining along their own line at 16.7 mm"),
    ("dx16.7_hg1", "hourglass springs on the bars, no artificial stress, at 16.7 mm"),
    ("dx16.7_cs40.4_5_hg1", "the springs and the Cowper-Symonds steel at 16.7 mm"),
]


def scene_of(run, solve):
    """The scene the run was made from: `rcsph-solve scene` on its first checkpoint."""
    first = sorted(glob.glob(os.path.join(run, "checkpoints", "ckpt_*.bin")))[0]
    text = subprocess.run([solve, "scene", first], check=True, capture_output=True, text=True).stdout
    return tomllib.loads(text)


def p_us(fy):
    """Static flexural capacity (kN) of the assumed section: 4 M_u / L."""
    t = AS * fy
    a = t / (0.85 * FC * B)
    return 4 * t * (D - a / 2) / L / 1e3


def main(out, solve):
    print("| case | fy (MPa) | v0 (m/s) | E (J, full beam) | P_us (kN) | peak (mm) | time to peak (ms) "
          "| residual, relative to the supports, mean 54-60 ms (mm) | D1 = 0.42 E / P_us (mm) "
          "| residual / D1 | E / (P_us residual) | support reaction, mean 10 ms to peak (kN, half model) "
          "| artificial stress work (J, share of input) |")
    print("|" + "---|" * 13)
    for name, what in CASES:
        run = os.path.join(out, "residual_" + name, "run")
        if not os.path.exists(os.path.join(run, "summary.json")):
            continue
        sc = scene_of(run, solve)
        bar = sc["beam"]["bars"][0]["material"]
        fy = sc["materials"][bar]["yield_stress"] / 1e6
        mass, v = sc["impactor"]["mass"], sc["impactor"]["velocity"]
        rows = list(csv.DictReader(open(os.path.join(run, "history.csv"))))
        t = [float(r["time_s"]) for r in rows]
        mid = [float(r["midspan_disp_m"]) for r in rows]
        k = max(range(len(rows)), key=lambda i: mid[i])
        tail = [float(r["relative_disp_m"]) for r, ti in zip(rows, t) if ti >= 0.054]
        res = 1e3 * sum(tail) / len(tail)
        e = 0.5 * mass * v * v
        p = p_us(fy)
        d1 = 0.42 * e / p
        reaction = [float(r["support_force_n"]) for r, ti in zip(rows, t) if 0.01 <= ti <= t[k]]
        art, inp = float(rows[-1]["artificial_stress_j"]), float(rows[-1]["input_j"])
        print(f"| {name}: {what} | {fy:g} | {v:g} | {e:.0f} | {p:.2f} | {1e3 * mid[k]:.2f} | {1e3 * t[k]:.2f} "
              f"| {res:.2f} | {d1:.2f} | {res / d1:.2f} | {e / (p * res):.3f} "
              f"| {sum(reaction) / len(reaction) / 1e3:.1f} | {art:.0f} ({100 * art / inp:.1f} %) |")


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    default = os.path.join(here, "..", "..", "target", "release", "rcsph-solve")
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else default)
