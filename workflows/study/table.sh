#!/usr/bin/env bash
# Tabulates the study's finished runs (OUT/*/run/summary.json and history.csv) as Markdown.
# Residual = mid-span deflection at the end of the run; eroded = particles eroded by then;
# energy error = largest |energy_error|.
# The reference is the Richardson extrapolation of the peaks of the three finest resolution runs
# (eta 1.3, cfl 0.3; a quarter model is its dx's resolution run where no half model has that dx,
# the two giving the same mid-span history within 1 %), with the observed order p solved from
# (f1 - f2)/(f2 - f3) = (h1^p - h2^p)/(h2^p - h3^p) by bisection; every run gets the error of
# its peak against it where it is the same model at other numerical settings (dx, eta, cfl, the
# quarter model, the corrected gradient; not erosion off or another impactor), and
# OUT/pareto.csv (case,wall_s,peak_m,error) of those rows feeds `rcsph-post pareto`.
#
#   table.sh [OUT [EARLIER_ROWS...]]
#   REFERENCE=finest table.sh ...   where the three finest give no Richardson limit, the errors
#                                   (and pareto.csv) are the differences from the finest
#                                   resolution run's peak instead, said so under the table
#
# Every run's row (name particles steps wall_s particle_steps_per_s peak_m peak_time_s
# residual_m max_energy_error eroded) is also written to OUT/rows.txt, so that a study spread
# over machines can carry the rows of runs it no longer has: the rows of each EARLIER_ROWS file
# (lines starting with # are comments) join the table unless OUT has a run of the same name.
# An earlier row may give its wall_s and particle_steps_per_s as "-" (a run made in pieces, not
# timed as one): the table prints "-" and pareto.csv leaves the row out.
set -eu
out=${1:-out}
[ $# -gt 0 ] && shift
num() { sed -n "s/.*\"$2\": *\([-0-9.eE+]*\).*/\1/p" "$1"; }
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
for s in "$out"/*/run/summary.json; do
    [ -f "$s" ] || continue
    run=$(dirname "$s"); name=$(basename "$(dirname "$run")")
    awk -F, -v name="$name" -v parts="$(num "$s" particles)" -v steps="$(num "$s" steps)" \
        -v wall="$(num "$s" wall_s)" -v pss="$(num "$s" particle_steps_per_s)" \
        -v peak="$(num "$s" peak_midspan_disp_m)" -v tpeak="$(num "$s" peak_midspan_time_s)" '
        NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
        { d = $col["midspan_disp_m"]; e = $col["energy_error"]; if (e < 0) e = -e; if (e > emax) emax = e
          ero = ("eroded" in col) ? $col["eroded"] : "-" }
        END { printf "%s %s %s %s %s %s %s %s %s %s\n", name, parts, steps, wall, pss, peak, tpeak, d, emax, ero }
    ' "$run/history.csv" >> "$rows"
done
for earlier in "$@"; do
    [ -f "$earlier" ] || { echo "table.sh: $earlier: no such file of earlier rows" >&2; exit 2; }
    grep -v '^#' "$earlier" | while read -r name rest; do
        [ -n "$name" ] || continue
        awk -v n="$name" '$1 == n { found = 1 } END { exit !found }' "$rows" || echo "$name $rest" >> "$rows"
    done
done
{ echo "# name particles steps wall_s particle_steps_per_s peak_m peak_time_s residual_m max_energy_error eroded"
  sort -k1,1 "$rows"; } > "$out/rows.txt"
# The resolution runs, one per dx (the half model where a quarter has the same dx), finest first,
# as "DX NAME_REST particles steps wall_s particle_steps_per_s peak_m ...".
resolution() {
    grep -E '^dx[0-9.]+_eta1\.3_cfl0\.3(_quarter)? ' "$rows" | sed 's/^dx\([0-9.]*\)_/\1 /' |
        awk '{ print $1, ($2 ~ /_quarter$/), $0 }' | sort -k1,1g -k2,2n | awk '!seen[$1]++' |
        cut -d' ' -f3-
}
# Richardson from the three finest resolution runs: "ok P FINF H1 H2 H3 F1 F2 F3 W1 W2 W3" or
# "no MESSAGE".
rich=$(resolution | head -3 | awk '
    { h[NR] = $1; f[NR] = $7; w[NR] = $5 }
    END {
        if (NR < 3) { print "no (fewer than three resolution runs: no Richardson extrapolation)"; exit }
        r = (f[1] - f[2]) / (f[2] - f[3]);
        if ((f[1] - f[2]) * (f[2] - f[3]) <= 0) { printf "no Peaks not monotone in dx (%.2f, %.2f, %.2f mm at dx %s, %s, %s): no Richardson extrapolation.\n", 1e3*f[1], 1e3*f[2], 1e3*f[3], h[1], h[2], h[3]; exit }
        lo = 0.05; hi = 8;
        g0 = (h[1]^lo - h[2]^lo) / (h[2]^lo - h[3]^lo) - r; g8 = (h[1]^hi - h[2]^hi) / (h[2]^hi - h[3]^hi) - r;
        if ((g0 < 0) == (g8 < 0)) { printf "no Peaks %.2f, %.2f, %.2f mm at dx %s, %s, %s: the differences do not shrink with dx as any order p in (0.05, 8) would make them (they diverge): no Richardson extrapolation.\n", 1e3*f[1], 1e3*f[2], 1e3*f[3], h[1], h[2], h[3]; exit }
        for (k = 0; k < 200; k++) {
            p = 0.5 * (lo + hi);
            g = (h[1]^p - h[2]^p) / (h[2]^p - h[3]^p) - r;
            glo = (h[1]^lo - h[2]^lo) / (h[2]^lo - h[3]^lo) - r;
            if ((g < 0) == (glo < 0)) lo = p; else hi = p;
        }
        c = (f[1] - f[2]) / (h[1]^p - h[2]^p); finf = f[1] - c * h[1]^p;
        printf "ok %.17g %.17g %s %s %s %s %s %s %s %s %s\n", p, finf, h[1], h[2], h[3], f[1], f[2], f[3], w[1], w[2], w[3];
    }')
read -r status p finf h1 h2 h3 f1 f2 f3 w1 w2 w3 <<< "$rich"
[ "$status" = ok ] || finf=none
# The finest resolution run as the reference, when asked for and there is no limit: "DX PEAK".
finest=""
if [ "$status" != ok ] && [ "${REFERENCE:-}" = finest ]; then
    finest=$(resolution | head -1 | awk '{ print $1, $7 }')
    [ -n "$finest" ] && finf=${finest#* }
fi
echo "| case | particles | steps | wall (s) | particle-steps/s | peak (mm) | time to peak (ms) | residual at end (mm) | eroded at end | energy error | peak error vs reference |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
same='^dx[0-9.]+_eta[0-9.]+_cfl[0-9.]+(_quarter|_corrected)?$'
sort -k1,1 "$rows" | awk -v finf="$finf" -v same="$same" '{
    err = (finf == "none") ? "-" : ($1 !~ same) ? "(other model)" : sprintf("%+.1f %%", 100 * ($6 - finf) / finf);
    wall = ($4 == "-") ? "-" : sprintf("%.1f", $4); pss = ($5 == "-") ? "-" : sprintf("%.3g", $5);
    printf "| %s | %d | %d | %s | %s | %.2f | %.2f | %.2f | %s | %.1e | %s |\n", $1, $2, $3, wall, pss, 1e3*$6, 1e3*$7, 1e3*$8, $10, $9, err }'
if [ "$status" = ok ]; then
    printf '\nRichardson from dx = %s, %s, %s m: observed order p = %.2f, extrapolated peak %.2f mm.\n\n' \
        "$h1" "$h2" "$h3" "$p" "$(awk -v f="$finf" 'BEGIN { print 1e3 * f }')"
    echo "| dx (m) | peak (mm) | error vs extrapolation | wall (s) |"
    echo "|---|---|---|---|"
    # Coarsest first.
    for run in "$h3 $f3 $w3" "$h2 $f2 $w2" "$h1 $f1 $w1"; do
        awk -v run="$run" -v finf="$finf" 'BEGIN { split(run, r, " ")
            wall = (r[3] == "-") ? "-" : sprintf("%.1f", r[3])
            printf "| %s | %.2f | %+.1f %% | %s |\n", r[1], 1e3*r[2], 100*(r[2]-finf)/finf, wall }'
    done
else
    printf '\n%s\n' "${rich#no }"
    [ -z "$finest" ] || printf '\nThe errors above are differences from the finest resolution run (dx = %s m, peak %.2f mm), not errors against a converged answer.\n' \
        "${finest% *}" "$(awk -v f="$finf" 'BEGIN { print 1e3 * f }')"
fi
# pareto.csv: every run of the same model against the reference, where there is one.
if [ "$finf" != none ]; then
    { echo "case,wall_s,peak_m,error"
      sort -k1,1 "$rows" | awk -v finf="$finf" -v same="$same" '$1 ~ same && $4 != "-" { printf "%s,%s,%s,%.6g\n", $1, $4, $6, ($6 - finf) / finf }'
    } > "$out/pareto.csv"
else
    rm -f "$out/pareto.csv"
fi
