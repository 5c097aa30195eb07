#!/usr/bin/env bash
# Builds the libFuzzer targets with clang, AddressSanitizer and UndefinedBehaviorSanitizer in
# build-fuzz/ and runs each for SECONDS (default 600) on its seed corpus (fuzz/corpus/NAME, the
# bundled files). A crash, a hang (> 10 s per input) or a sanitizer report stops the run and leaves
# the input in build-fuzz/NAME-findings/; keep it as a regression test.
# Usage: scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
bash scripts/install-deps.sh >/dev/null
if ! dpkg -s clang-14 libclang-rt-14-dev >/dev/null 2>&1; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q clang-14 libclang-rt-14-dev >/dev/null
fi
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g"
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCONTACTCAL_FUZZ=ON -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target table_fuzz parameter_fuzz campaign_fuzz
# Seed corpora: the bundled tables, parameter files and campaign.
mkdir -p build-fuzz/corpus/{table,parameters,campaign}
cp data/sets/*.csv fuzz/corpus/table/* build-fuzz/corpus/table/ 2>/dev/null || true
cp data/sets/params/*.json fuzz/corpus/parameters/* build-fuzz/corpus/parameters/ 2>/dev/null || true
cp data/sets/campaign.json fuzz/corpus/campaign/* build-fuzz/corpus/campaign/ 2>/dev/null || true
status=0
for pair in table:table_fuzz parameters:parameter_fuzz campaign:campaign_fuzz; do
  corpus=${pair%%:*} target=${pair##*:}
  mkdir -p "build-fuzz/$target-findings"
  echo "fuzzing $target for $seconds s" >&2
  if ! ASAN_OPTIONS=detect_leaks=1 "build-fuzz/fuzz/$target" -max_total_time="$seconds" -timeout=10 \
      -artifact_prefix="build-fuzz/$target-findings/" -print_final_stats=1 \
      "build-fuzz/corpus/$corpus" 2> "build-fuzz/$target.log"; then
    echo "$target: FOUND a failure, see build-fuzz/$target.log and build-fuzz/$target-findings/" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "build-fuzz/$target.log" >&2 || true
  fi
done
exit $status
