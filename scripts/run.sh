#!/usr/bin/env bash
# Sets everything up and runs the main job on the bundled data.
# Today that is the impact replay of the bundled borosilicate-on-Si parameter set; `calibrate run`
# on the bundled campaign replaces it once the fitting issue lands.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p results
./build/cli/calibrate simulate impact --params data/sets/params/glass_sphere_on_si_hertz.json \
  --set protocol.tangential_speed=0.1 -o results/impact.csv
