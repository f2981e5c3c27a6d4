#!/usr/bin/env bash
# The table of docs/validation.md, "The model variants", from the runs of `make variants OUT=OUT`:
# one Markdown row per finished OUT/{k2000,s800}_{dppc,avg,avg_ero,dp}/run (summary.json and
# history.csv, as rcsph-solve writes them). W is the stress work of the run (summary.json's
# stress_work_j), beside the material dissipation (material_dissipation_j) and the input energy
# (input_j of the last history row), J, of the model as run (half or quarter); A is the work the
# artificial stress's forces did on the particles, W - dissipation - internal_j (src/energy.rs:
# internal = stress work - material dissipation - artificial-stress work), positive where they
# put energy in. "relative" is the deflection at the end relative to the supports (the last
# relative_disp_m; "-" for a history written before that column), the residual also when the beam
# has left its rollers.
#
#   variants_table.sh OUT
set -eu
out=${1:?usage: variants_table.sh OUT}
num() { sed -n "s/.*\"$2\": *\([-0-9.eE+]*\).*/\1/p" "$1"; }
label() {
    case $1 in
        dppc) echo "DPPC" ;;
        avg) echo "DPPC + average velocity" ;;
        avg_ero) echo "DPPC + average velocity + erosion (default)" ;;
        dp) echo "DP (no cap)" ;;
    esac
}
echo "| variant | particles | wall (s) | peak (mm) at (ms) | at the end (mm) | relative (mm) | peak impact force (kN) | largest energy error | cracked / crushed / eroded | W / dissipation / input (J) | A (J) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for spec in k2000 s800; do
    for v in dppc avg avg_ero dp; do
        run="$out/${spec}_$v/run"
        s="$run/summary.json"
        [ -f "$s" ] || continue
        awk -F, -v name="$(echo "$spec" | tr a-z A-Z) $(label "$v")" -v parts="$(num "$s" particles)" \
            -v wall="$(num "$s" wall_s)" -v peak="$(num "$s" peak_midspan_disp_m)" \
            -v tpeak="$(num "$s" peak_midspan_time_s)" -v force="$(num "$s" peak_impact_force_n)" \
            -v work="$(num "$s" stress_work_j)" -v diss="$(num "$s" material_dissipation_j)" '
            NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
            { e = $col["energy_error"]; if (e < 0) e = -e; if (e > emax) emax = e; last = $0 }
            END {
                split(last, r, ",")
                rel = ("relative_disp_m" in col) ? sprintf("%.2f", 1e3 * r[col["relative_disp_m"]]) : "-"
                printf "| %s | %d | %.0f | %.2f at %.1f | %.2f | %s | %.1f | %.1e | %d / %d / %d | %.0f / %.0f / %.0f | %.0f |\n",
                    name, parts, wall, 1e3 * peak, 1e3 * tpeak, 1e3 * r[col["midspan_disp_m"]], rel, force / 1e3, emax,
                    r[col["cracked"]], r[col["crushed"]], r[col["eroded"]],
                    work, diss, r[col["input_j"]], work - diss - r[col["internal_j"]]
            }' "$run/history.csv"
    done
done
