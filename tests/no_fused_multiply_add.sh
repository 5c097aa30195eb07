#!/bin/sh
# The objects compiled with the packs' options (CMakeLists.txt, CONTACTCAL_PACK_OPTIONS) must hold
# no fused multiply-add: the bed's packed and one-contact loops give the same bits, and the same as
# the baseline build, only while every product and sum is rounded apart. -ffp-contract=off keeps
# GCC from fusing them, except in the multiply-add-subtract that GCC 12's SLP vectorizer forms in
# the AVX-512 builds (vfmaddsub, from neighbouring lanes "a + p" and "b - p" with p a product).
# Usage:
#   no_fused_multiply_add.sh OBJDUMP FILE...   (object files or static libraries)
# Prints each fused instruction found, with its file, and exits 1 if there is any.
objdump=$1
shift
status=0
for file in "$@"; do
  found=$("$objdump" -d --no-show-raw-insn "$file" |
          grep -E '[[:space:]]v?f(n)?m(add|sub)(sub|add)?[0-9]*[ps][sd][[:space:]]')
  if [ -n "$found" ]; then
    echo "$file: fused multiply-add instructions, which round differently from the baseline build:"
    echo "$found"
    status=1
  else
    echo "$file: no fused multiply-add instruction"
  fi
done
exit $status
