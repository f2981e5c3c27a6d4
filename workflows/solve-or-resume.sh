#!/usr/bin/env bash
# Runs rcsph-solve on PARTICLES into RUNDIR, continuing an interrupted run where it stopped.
#
#   solve-or-resume.sh SOLVE PARTICLES RUNDIR [solver options...]
#
# A run directory remembers the checksum of the particle set it was started from
# (RUNDIR/.particles.cksum). If the particle set is the same, the newest checkpoint that the
# solver accepts (it verifies the checksum; a bad one exits 2) is continued; older ones are tried
# in turn. If the particle set changed, or no checkpoint is usable, the run starts from zero.
set -u
solve=$1 particles=$2 run=$3
shift 3
sum=$(cksum < "$particles")
if [ -d "$run" ] && [ "$(cat "$run/.particles.cksum" 2>/dev/null)" != "$sum" ]; then
    echo "solve-or-resume: $particles changed since $run was started: starting from zero" >&2
    rm -rf "$run"
fi
if [ -d "$run/checkpoints" ]; then
    for ck in $(ls -1r "$run"/checkpoints/ckpt_*.bin 2>/dev/null); do
        echo "solve-or-resume: continuing from $ck" >&2
        "$solve" --restart "$ck" -o "$run" "$@"
        rc=$?
        [ $rc -eq 2 ] && { echo "solve-or-resume: $ck not usable, trying an older one" >&2; continue; }
        exit $rc
    done
fi
rm -rf "$run"
mkdir -p "$run"
echo "$sum" > "$run/.particles.cksum"
exec "$solve" "$particles" -o "$run" "$@"
