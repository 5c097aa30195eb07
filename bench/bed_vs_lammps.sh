#!/usr/bin/env bash
# The bed benchmark, side by side with Debian's LAMMPS on the same settled bed and physics
# (linear spring-dashpot normal, linear tangential history with Coulomb yield, gravity, base wall).
# Deposits the chapter's 2178-particle bed and an 8x one once (cached in build/bench/bed/), runs
# bed_bench's table, then ROUNDS rounds (default 5) of LAMMPS on one core and contactcal's linear
# 1-thread case back to back, alternating which runs first; each code times three runs of the
# same length after the same 20-step start and reports its fastest. Prints each round's ratio and
# the median. On a shared VM the rate of either code drifts by +-30% over minutes; the two runs of
# a round see the same machine, so the median of the per-round ratios is the figure to quote.
# Then ROUNDS rounds of the bed alone: 2 threads against 1 on the 2178 and the 64x bed, the 64x
# bed's cost per particle-step against the 2178 one's (linear law), 2 threads against 1 with the
# chapter's bed law, and the full law's cost against the linear law's, each a per-round ratio and
# its median; with each round, the time a value takes from one core to the other and back
# (bed_bench --core-round-trip), on which the small bed's two-thread rate depends.
# Usage: bench/bed_vs_lammps.sh [--quick] [--rounds ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=5
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds)
      [ $# -ge 2 ] && [[ "$2" =~ ^[1-9][0-9]*$ ]] || {
        echo "bed_vs_lammps.sh: --rounds expects a whole number >= 1, found '${2-}'" >&2; exit 2; }
      rounds=$2; shift 2 ;;
    --quick) args+=("$1"); shift ;;
    *) echo "bed_vs_lammps.sh: unknown option '$1' (expected --quick or --rounds N)" >&2; exit 2 ;;
  esac
done
out=build/bench/bed
mkdir -p "$out"
law=(--set normal.model=linear --set normal.stiffness=307.2 --set normal.damping=0.2057
     --set adhesion.model=none --set sinter.model=none)
# A cached bed of an earlier restart format (the header names it) is deposited again.
for cached in "$out/settled.bin" "$out/settled_8x.bin"; do
  if [ -f "$cached" ] && [ "$(head -c 8 "$cached")" != "CCBEDRS3" ] &&
     [ "$(head -c 8 "$cached")" != "CCBEDRS4" ]; then
    echo "$cached is of an earlier restart format: depositing it again" >&2
    rm -f "$cached"
  fi
done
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
build/bench/bed_bench "$out/settled.bin" --settled-8x "$out/settled_8x.bin" --lammps "$out/lammps" ${args[@]+"${args[@]}"} | tee "$out/contactcal.txt"
if ! command -v lmp >/dev/null; then echo "lmp (Debian package lammps) not found: no comparison" >&2; exit 0; fi
# particle-steps/s of the fastest of the deck's three timed runs, as bed_bench reports the fastest
# of its three ("Loop time of T on 1 procs for N steps with M atoms"; the first, 20-step run only
# builds the neighbour list and is left out)
# The one-core runs of a round all on one CPU (`pinned`), the rounds taking the CPUs in turn: on a
# VM one vCPU can run the bed 1.45x slower than the other for minutes (a busy neighbour on its
# host core; session 27 saw 76..79 against 53..54 ns a particle-step), and runs left to the
# scheduler then alternate between the two, so that a round compared a code on one vCPU with the
# other code on the other.
cpus=$(nproc 2>/dev/null || echo 1)
pin_cpu=0
pinned() {
  if command -v taskset >/dev/null && [ "$cpus" -gt 1 ]; then taskset -c "$pin_cpu" "$@"; else "$@"; fi
}
lammps_rate() {
  (cd "$out/lammps" && export OMP_NUM_THREADS=1 && pinned lmp -in bed.in -log log.lammps -screen none)
  awk '/^Loop time of/ { if (++k > 1 && (best == "" || $9 * $12 / $4 > best)) best = $9 * $12 / $4 }
       END { print best }' "$out/lammps/log.lammps"
}
ours_rate() {
  pinned build/bench/bed_bench "$out/settled.bin" --only linear:1:1 ${args[@]+"${args[@]}"} |
    awk '/contactcal_linear_1thread_particle_steps_per_second/ {print $2}'
}
# particle-steps/s of one bed_bench case LAW:COPIES:THREADS (the table's rate column, in M)
case_rate() {
  local run=(build/bench/bed_bench "$out/settled.bin" --only "$1" ${args[@]+"${args[@]}"})
  if [[ "$1" == *:1 ]]; then pinned "${run[@]}"; else "${run[@]}"; fi |
    awk '$1 ~ /^(linear|chapter|full)$/ {print $4}'
}
# the median of the numbers on stdin, with the lowest and highest: "median lowest highest"
median_of() {
  sort -g | awk '{r[NR] = $1} END {
    printf "%.2f %.2f %.2f\n", NR % 2 ? r[(NR + 1) / 2] : 0.5 * (r[NR / 2] + r[NR / 2 + 1]), r[1], r[NR] }'
}
echo "LAMMPS (gran/hooke/history, 1 core) against contactcal's bed (linear law, 1 thread), $rounds rounds:"
ratios=()
for round in $(seq "$rounds"); do
  pin_cpu=$(((round - 1) % cpus))
  if [ $((round % 2)) -eq 1 ]; then theirs=$(lammps_rate); ours=$(ours_rate)
  else ours=$(ours_rate); theirs=$(lammps_rate); fi
  if [ -z "$theirs" ] || [ -z "$ours" ]; then
    echo "bed_vs_lammps.sh: round $round gave no rate (LAMMPS: '$theirs', contactcal: '$ours');" \
      "see $out/lammps/log.lammps" >&2
    exit 1
  fi
  ratio=$(awk -v a="$ours" -v b="$theirs" 'BEGIN {printf "%.3f", a / b}')
  ratios+=("$ratio")
  awk -v r="$round" -v a="$ours" -v b="$theirs" -v q="$ratio" 'BEGIN {
    printf "  round %d: LAMMPS %.2f M particle-steps/s, contactcal %.2f M, ratio %s", r, b / 1e6, a / 1e6, q }'
  if command -v taskset >/dev/null && [ "$cpus" -gt 1 ]; then echo " (CPU $pin_cpu)"; else echo; fi
done
neighbours=$(awk '/^Ave neighs\/atom/ {v=$4} END {print v}' "$out/lammps/log.lammps")
printf '%s\n' "${ratios[@]}" | sort -g | awk -v nb="$neighbours" '{r[NR] = $1} END {
  median = NR % 2 ? r[(NR + 1) / 2] : 0.5 * (r[NR / 2] + r[NR / 2 + 1])
  printf "LAMMPS half list: %.1f neighbours/atom\n", nb
  printf "ratio contactcal / LAMMPS: median %.2f over %d rounds (lowest %.2f, highest %.2f)\n", median, NR, r[1], r[NR] }'
# The bed's own targets (issue 5), in rounds as well: within a round the cases run back to back,
# so that their ratios see the same machine. 2 threads against 1 on the 2178 and the 64x bed
# (target >= 1.7), and the cost per particle-step of the 64x bed against the 2178 one (<= 1.3).
# Also, on the 2178 bed, 2 threads against 1 with the chapter's bed law (plastic, adhesive,
# sintering: the law `calibrate bed` runs), and the full chapter law's cost per particle-step
# against the linear law's (1 thread; target <= 2).
echo "contactcal's bed, $rounds rounds: 2 threads / 1 thread, and the 64x bed's cost per particle-step / the 2178 bed's (1 thread), linear law; the chapter's bed law on 2 threads / 1; the full law's cost / the linear law's (1 thread):"
small_scaling=(); large_scaling=(); growth=(); chapter_scaling=(); full_cost=()
for round in $(seq "$rounds"); do
  pin_cpu=$(((round - 1) % cpus))
  if [ $((round % 2)) -eq 1 ]; then
    a=$(case_rate linear:1:1); b=$(case_rate linear:1:2); c=$(case_rate linear:64:1); d=$(case_rate linear:64:2)
    e=$(case_rate chapter:1:1); f=$(case_rate chapter:1:2); g=$(case_rate full:1:1)
  else
    g=$(case_rate full:1:1); f=$(case_rate chapter:1:2); e=$(case_rate chapter:1:1)
    d=$(case_rate linear:64:2); c=$(case_rate linear:64:1); b=$(case_rate linear:1:2); a=$(case_rate linear:1:1)
  fi
  if [ -z "$a" ] || [ -z "$b" ] || [ -z "$c" ] || [ -z "$d" ] || [ -z "$e" ] || [ -z "$f" ] || [ -z "$g" ]; then
    echo "bed_vs_lammps.sh: round $round of the scaling gave no rate ('$a' '$b' '$c' '$d' '$e' '$f' '$g')" >&2
    exit 1
  fi
  trip=$(build/bench/bed_bench --core-round-trip | awk -F': ' '{print $2}')
  small_scaling+=("$(awk -v x="$a" -v y="$b" 'BEGIN {printf "%.3f", y / x}')")
  large_scaling+=("$(awk -v x="$c" -v y="$d" 'BEGIN {printf "%.3f", y / x}')")
  growth+=("$(awk -v x="$a" -v y="$c" 'BEGIN {printf "%.3f", x / y}')")
  chapter_scaling+=("$(awk -v x="$e" -v y="$f" 'BEGIN {printf "%.3f", y / x}')")
  full_cost+=("$(awk -v x="$a" -v y="$g" 'BEGIN {printf "%.3f", x / y}')")
  echo "  round $round: linear law, 2178 bed $a / $b, 64x bed $c / $d M particle-steps/s (1 / 2 threads); chapter's bed law, 2178 bed $e / $f M particle-steps/s (1 / 2 threads); full law, 2178 bed $g M particle-steps/s (1 thread); core round trip $trip$(command -v taskset >/dev/null && [ "$cpus" -gt 1 ] && echo "; one-thread runs on CPU $pin_cpu")"
done
read -r m lo hi < <(printf '%s\n' "${small_scaling[@]}" | median_of)
echo "2 threads / 1 thread, 2178 bed: median $m (lowest $lo, highest $hi)"
read -r m lo hi < <(printf '%s\n' "${large_scaling[@]}" | median_of)
echo "2 threads / 1 thread, 64x bed: median $m (lowest $lo, highest $hi)"
read -r m lo hi < <(printf '%s\n' "${growth[@]}" | median_of)
echo "cost per particle-step, 64x bed / 2178 bed (1 thread): median $m (lowest $lo, highest $hi)"
read -r m lo hi < <(printf '%s\n' "${chapter_scaling[@]}" | median_of)
echo "2 threads / 1 thread, 2178 bed, the chapter's bed law: median $m (lowest $lo, highest $hi)"
read -r m lo hi < <(printf '%s\n' "${full_cost[@]}" | median_of)
echo "cost per particle-step, full law / linear law (2178 bed, 1 thread): median $m (lowest $lo, highest $hi)"
