cmake_minimum_required(VERSION 3.25)
project(contactcal VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CONTACTCAL_WERROR "Treat warnings as errors (on in CI)" OFF)
if(DEFINED ENV{CI})
  set(CONTACTCAL_WERROR ON)
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CONTACTCAL_WERROR)
  add_compile_options(-Werror)
endif()

# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh, run by
# .ci/run). -g1 (line tables) is all a sanitizer report needs, and a quarter less compile time
# than -g; no benchmarks (timing instrumented code measures the instrumentation).
# UBSan's null, alignment, object-size, pointer-overflow and vptr checks are left out: they guard
# every reference to an Eigen vector, made bed.cpp take 2.5x as long to compile and the bed run 3x
# slower. What stays uncaught is small: a null access still faults and ASan reports where, an
# access past an object is an ASan overflow, x86 tolerates misalignment (Eigen's fixed 3-vectors
# need none), and no polymorphic class is in a hot loop.
option(CONTACTCAL_SANITIZE "Build for the sanitizer test run (ASan + UBSan)" OFF)
if(CONTACTCAL_SANITIZE)
  set(CONTACTCAL_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
      -fno-sanitize=null,alignment,object-size,pointer-overflow,vptr)
  add_compile_options(${CONTACTCAL_SANITIZERS} -fno-omit-frame-pointer -g1)
  add_link_options(${CONTACTCAL_SANITIZERS})
  # Eigen must allocate as the non-sanitized Ceres library does (glibc malloc is 16-byte
  # aligned); otherwise Eigen objects made by libceres and freed in our code look like overflows.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_compile_definitions(CONTACTCAL_SANITIZED=1)  # contact/include/contactcal/contact/scalar.h
endif()

# libFuzzer targets (scripts/fuzz.sh, clang). The libraries they call are compiled with the
# fuzzer's coverage instrumentation too: without it libFuzzer sees only the targets' own few lines
# (89 edges for the CSV reader) and mutates blindly.
option(CONTACTCAL_FUZZ "Build the libFuzzer targets only (clang; scripts/fuzz.sh)" OFF)
if(CONTACTCAL_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# AVX2 for the code that evaluates contacts several at a time (contact/include/contactcal/contact/
# pack.h): the bed's pair loop (dem/src/bed.cpp) and the contact benchmarks. Without AVX a pack of
# four lanes is split into SSE2 halves and runs slower than one contact at a time, so the pair
# loop then takes the one-contact law. On by default where the build machine runs AVX2 code
# (checked below); only those files get -mavx2, as the libraries users link (Ceres) are built for
# baseline x86-64. No -mfma (the AVX-512 set below needs it, with the same -ffp-contract=off):
# without fused multiply-adds every product and sum is rounded as in
# the baseline build (-ffp-contract=off says so explicitly).
include(CheckCXXSourceRuns)
set(CMAKE_REQUIRED_FLAGS -mavx2)
check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx2\") ? 0 : 1; }"
                      CONTACTCAL_HOST_RUNS_AVX2)
unset(CMAKE_REQUIRED_FLAGS)
option(CONTACTCAL_AVX2 "Evaluate the bed's pair contacts four at a time with AVX2"
       ${CONTACTCAL_HOST_RUNS_AVX2})
# Where the build machine has AVX-512 (F, VL, DQ), the same four-lane packs are compiled with its
# 32 vector registers instead of AVX2's 16: the packed laws spill less (the linear law's pair
# loop has 169 instead of 294 vector loads and stores on the stack, objdump) and run faster
# (bed_bench --only linear:1:1 and full:1:1, five alternating rounds: 66.2 against 78.5 and 122.0
# against 131.2 ns a particle-step, docs/performance.md, session 20). No 512-bit vectors or moves
# (-mprefer-vector-width=256 -mmove-max=256 -mstore-max=256): with the first two flags alone GCC
# copied the packs' structs with 512-bit moves, and the gathered-history benchmark ran slower
# than with AVX2 (23.4..26.5 against 20.6..21.7 ns a contact). Eigen requires -mfma with
# -mavx512f; -ffp-contract=off still keeps GCC from fusing products and sums, so every rounding
# is the baseline build's (the 150-particle bed's files are byte for byte those of the AVX2 build;
# tests/pack_test.cpp, PackOptionsRoundTheOneContactLawAsTheBaselineBuild, checks it), with one
# exception: GCC 12's SLP vectorizer forms multiply-add-subtracts (vfmaddsub) from neighbouring
# "a + p" and "b - p" regardless, so the laws are written without that shape, and the test
# Build.PackedObjectsHoldNoFusedMultiplyAdd fails on any fused instruction in their objects.
# Checked with every flag, so that a compiler without one (-mmove-max is GCC 12's) leaves it off.
set(CONTACTCAL_AVX512VL_OPTIONS -mfma -mavx512f -mavx512vl -mavx512dq -mprefer-vector-width=256
    -mmove-max=256 -mstore-max=256)
list(JOIN CONTACTCAL_AVX512VL_OPTIONS " " CMAKE_REQUIRED_FLAGS)
check_cxx_source_runs("int main() {
  return __builtin_cpu_supports(\"avx512f\") && __builtin_cpu_supports(\"avx512vl\") &&
         __builtin_cpu_supports(\"avx512dq\") ? 0 : 1;
}" CONTACTCAL_HOST_RUNS_AVX512VL)
unset(CMAKE_REQUIRED_FLAGS)
option(CONTACTCAL_AVX512VL "Compile the four-lane packs with AVX-512VL's 32 vector registers"
       ${CONTACTCAL_HOST_RUNS_AVX512VL})
set(CONTACTCAL_PACK_OPTIONS "")
if(CONTACTCAL_AVX2 AND NOT CONTACTCAL_SANITIZE AND NOT CONTACTCAL_FUZZ)
  set(CONTACTCAL_PACK_OPTIONS -mavx2 -ffp-contract=off)
  if(CONTACTCAL_AVX512VL)
    list(APPEND CONTACTCAL_PACK_OPTIONS ${CONTACTCAL_AVX512VL_OPTIONS})
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(GSL REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_path(FCCP_INCLUDE_DIR libfccp/csv.h REQUIRED)

configure_file(${CMAKE_SOURCE_DIR}/cli/version.h.in ${CMAKE_BINARY_DIR}/generated/contactcal/version.h @ONLY)

add_subdirectory(contact)
add_subdirectory(experiments)
add_subdirectory(data)
add_subdirectory(fit)

if(CONTACTCAL_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

add_subdirectory(dem)
add_subdirectory(cli)
add_subdirectory(tools)

enable_testing()
add_subdirectory(tests)
if(NOT CONTACTCAL_SANITIZE)
  add_subdirectory(bench)
endif()
