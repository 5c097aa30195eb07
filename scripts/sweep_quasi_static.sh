#!/usr/bin/env bash
# Sweeps the quasi-static protocols over their settings on the bundled parameter sets and reports
# every case that stops with an error (a solve that did not converge, an input refused): the
# search that found the rail's stalls of sessions 17 and 18 (docs/performance.md). Needs a build
# (scripts/build.sh). Prints one line per failed case and a count per protocol; exits 1 if any
# case failed. About 25 s on the session-18 VM.
# Usage: scripts/sweep_quasi_static.sh [CALIBRATE] (default build/cli/calibrate)
set -uo pipefail
cd "$(dirname "$0")/.."
calibrate=${1:-build/cli/calibrate}
if [ ! -x "$calibrate" ]; then
  echo "sweep_quasi_static.sh: $calibrate not found or not executable (run scripts/build.sh)" >&2
  exit 2
fi
params=data/sets/params
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
total_failed=0
# run PROTOCOL PARAMETER_FILE SETTING...: one case; prints it if it fails.
run() {
  local protocol=$1 file=$2
  shift 2
  local args=()
  for setting in "$@"; do args+=(--set "$setting"); done
  cases=$((cases + 1))
  if ! "$calibrate" simulate "$protocol" --params "$params/$file.json" "${args[@]}" \
       -o "$scratch/out.csv" >/dev/null 2>"$scratch/error.txt"; then
    failed=$((failed + 1))
    echo "FAILED $protocol $file $*: $(tail -1 "$scratch/error.txt")"
  fi
}
report() {
  echo "$1: $failed of $cases cases failed"
  total_failed=$((total_failed + failed))
  cases=0
  failed=0
}
cases=0
failed=0
for angle in 5 20 45 70 75 80 85 88; do
  for speed in 1e-6 1e-5 1e-3 3e-2 0.1; do
    for load in 1e-4 1e-3 1e-2; do
      run rail glass_sphere_on_si_rolling "protocol.rail_angle=${angle}deg" "protocol.speed=$speed" \
        "protocol.normal_load=$load"
      run rail glass_sphere_on_si_rolling "protocol.rail_angle=${angle}deg" "protocol.speed=$speed" \
        "protocol.normal_load=$load" adhesion.model=none
    done
  done
done
report "rail (degrees x m/s x N x adhesion on/off)"
for speed in 1e-6 1e-5 1e-3 3e-2 0.1; do
  for load in 1e-4 1e-3 1e-2; do
    run rolling glass_sphere_on_si_rolling "protocol.speed=$speed" "protocol.normal_load=$load"
    run rolling glass_sphere_on_si_rolling "protocol.speed=$speed" "protocol.normal_load=$load" \
      adhesion.model=none
  done
done
report "rolling (m/s x N x adhesion on/off)"
for file in glass_sphere_on_si_rolling glass_sphere_on_si_hertz colloid_probe_plastic; do
  for speed in 1e-6 1e-4 1e-2; do
    for load in 1e-5 1e-4 1e-3; do
      run friction_loop "$file" "protocol.speed=$speed" "protocol.normal_load=$load"
    done
  done
done
report "friction_loop (parameter set x m/s x N)"
for file in glass_sphere_on_si_rolling glass_sphere_on_si_hertz colloid_probe_plastic; do
  for load in 1e-4 1e-3 1e-2; do
    for rate in 1e-5 1e-3; do
      run indent "$file" "protocol.max_load=$load" "protocol.loading_rate=$rate" \
        "protocol.unloading_rate=$rate"
    done
  done
done
report "indent (parameter set x N x N/s)"
for file in glass_sphere_on_si_rolling glass_sphere_on_si_hertz colloid_probe_plastic polystyrene_sinter; do
  for speed in 1e-9 1e-7 1e-5; do
    for preload in 1e-7 1e-6 1e-4; do
      run pull_off "$file" "protocol.approach_speed=$speed" "protocol.retract_speed=$speed" \
        "protocol.preload=$preload"
    done
  done
done
report "pull_off (parameter set x m/s x N)"
[ "$total_failed" -eq 0 ]
