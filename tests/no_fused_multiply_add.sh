#!/bin/sh
# The objects compiled with the packs' options (CMakeLists.txt, CONTACTCAL_PACK_OPTIONS) must hold
# no fused multiply-add: the bed's packed and one-contact loops give the same bits, and the same as
# the baseline build, only while every product and sum is rounded apart. -ffp-contract=off keeps
# GCC from fusing them, except in the multiply-add-subtract that GCC 12's SLP vectorizer forms in
# the AVX-512 builds (vfmaddsub, from lanes "a + p" next to "b - p" with p a product). Usage:
#   no_fused_multiply_add.sh OBJDUMP LIBRARY
# Prints each fused instruction found and exits 1 if there is any.
objdump=$1
library=$2
found=$("$objdump" -d --no-show-raw-insn "$library" | grep -E '[[:space:]]v?f(n)?m(add|sub)(sub|add)?[0-9]*[ps][sd][[:space:]]' )
if [ -n "$found" ]; then
  echo "$library: fused multiply-add instructions, which round differently from the baseline build:"
  echo "$found"
  exit 1
fi
echo "$library: no fused multiply-add instruction"
