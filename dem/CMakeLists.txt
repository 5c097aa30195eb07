# The many-particle bed: uses contact/ for every law and data/ for files; OpenMP force loops.
find_package(OpenMP REQUIRED)
add_library(contactcal_dem src/bed.cpp src/stages.cpp)
target_include_directories(contactcal_dem PUBLIC include)
target_link_libraries(contactcal_dem PUBLIC contactcal_contact contactcal_data OpenMP::OpenMP_CXX)
if(CONTACTCAL_PACK_OPTIONS)
  # The pair loop on packs of contacts (top-level CMakeLists.txt, CONTACTCAL_AVX2).
  set(BED_OPTIONS ${CONTACTCAL_PACK_OPTIONS})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC's scheduling before register allocation, aware of the registers it leaves: the packed
    # laws spill less (the linear law's pair loop, with the AVX-512 set: 133 instead of 169 vector
    # loads and stores on the stack, objdump) and run faster (bed_bench --only linear:1:1, eight
    # alternating rounds: 59.6 against 60.9 ns a particle-step; full:1:1, four: 109.8 against
    # 113.9). Scheduling changes no rounding.
    list(APPEND BED_OPTIONS -fschedule-insns -fsched-pressure)
  endif()
  set_source_files_properties(src/bed.cpp PROPERTIES COMPILE_OPTIONS "${BED_OPTIONS}"
                              COMPILE_DEFINITIONS CONTACTCAL_PACKED_PAIR_LOOP)
endif()
if(CONTACTCAL_SANITIZE)
  # ASan poisons and unpoisons every Eigen temporary of the force loops as it leaves scope: the
  # bed ran 4x slower with that check (bed_bench --only linear:1:1: 0.17 against 0.66 M
  # particle-steps/s; 3.0 M uninstrumented), too slow for the sanitizer run's bed tests to fit CI.
  # The laws keep the check in their own tests, the two-body integrator's and the fits'.
  target_compile_options(contactcal_dem PRIVATE -fno-sanitize-address-use-after-scope)
endif()
