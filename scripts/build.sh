#!/usr/bin/env bash
# Configures and builds contactcal in build/ (Release). Warnings are errors when CI is set.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${CI:+-DCONTACTCAL_WERROR=ON} >/dev/null
cmake --build build -j"$(nproc)"
