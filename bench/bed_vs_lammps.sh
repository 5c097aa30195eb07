#!/usr/bin/env bash
# The bed benchmark, side by side with Debian's LAMMPS on the same settled bed and physics
# (linear spring-dashpot normal, linear tangential history with Coulomb yield, gravity, base wall).
# Deposits the chapter's 2178-particle bed and an 8x one once (cached in build/bench/bed/), runs
# bed_bench, then LAMMPS on one core, and prints the ratio. Usage: bench/bed_vs_lammps.sh [--quick]
set -euo pipefail
cd "$(dirname "$0")/.."
out=build/bench/bed
mkdir -p "$out"
law=(--set normal.model=linear --set normal.stiffness=307.2 --set normal.damping=0.2057
     --set adhesion.model=none --set sinter.model=none)
if [ ! -f "$out/settled.bin" ]; then
  echo "depositing the 2178-particle bed (once; a few minutes)..." >&2
  rm -rf "$out/deposit"
  build/cli/calibrate bed --stage deposit -o "$out/deposit" "${law[@]}" --set bed.vtk_interval=0 >&2
  cp "$(ls "$out"/deposit/restart_*.bin | tail -1)" "$out/settled.bin"
fi
if [ ! -f "$out/settled_8x.bin" ]; then
  echo "depositing the 8x bed, 17424 particles (once; about ten minutes)..." >&2
  rm -rf "$out/deposit_8x"
  build/cli/calibrate bed --stage deposit --particles 17424 -o "$out/deposit_8x" "${law[@]}" \
    --set bed.vtk_interval=0 >&2
  cp "$(ls "$out"/deposit_8x/restart_*.bin | tail -1)" "$out/settled_8x.bin"
fi
build/bench/bed_bench "$out/settled.bin" --settled-8x "$out/settled_8x.bin" --lammps "$out/lammps" "$@" | tee "$out/contactcal.txt"
ours=$(awk '/contactcal_linear_1thread_particle_steps_per_second/ {print $2}' "$out/contactcal.txt")
if ! command -v lmp >/dev/null; then echo "lmp (Debian package lammps) not found: no comparison" >&2; exit 0; fi
(cd "$out/lammps" && OMP_NUM_THREADS=1 lmp -in bed.in -log log.lammps -screen none)
# "Loop time of T on 1 procs for N steps with M atoms" (the last run is the timed one)
read -r seconds steps atoms < <(awk '/^Loop time of/ {t=$4; n=$9; m=$12} END {print t, n, m}' "$out/lammps/log.lammps")
theirs=$(awk -v t="$seconds" -v n="$steps" -v m="$atoms" 'BEGIN {print n * m / t}')
neighbours=$(awk '/^Ave neighs\/atom/ {v=$4} END {print v}' "$out/lammps/log.lammps")
awk -v a="$ours" -v b="$theirs" -v nb="$neighbours" 'BEGIN {
  printf "LAMMPS (gran/hooke/history, 1 core): %.2f M particle-steps/s (%.1f neighbours/atom)\n", b / 1e6, nb
  printf "contactcal bed (linear, 1 thread):    %.2f M particle-steps/s\n", a / 1e6
  printf "ratio contactcal / LAMMPS: %.2f\n", a / b }'
