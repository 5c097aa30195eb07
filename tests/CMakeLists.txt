include(GoogleTest)

# contactcal_test(name [extra sources...] [COST seconds]): COST, the longest of its tests, makes
# ctest start the long ones first (a fresh clone has no timing data, and a long test started last
# runs alone).
function(contactcal_test name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "COST" "")
  if(NOT ARG_COST)
    set(ARG_COST 0)
  endif()
  add_executable(${name} ${name}.cpp ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE contactcal_experiments contactcal_data contactcal_fit contactcal_dem
                        GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CONTACTCAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    CONTACTCAL_CALIBRATE="$<TARGET_FILE:calibrate>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES COST ${ARG_COST})
  # The physics under test runs in the libraries, built -O3 as users build them; the test files
  # are assertions around them, and -O1 takes a third off their compile time.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O1>)
  # One precompiled header for all tests (they share flags): parsing gtest, Eigen and the contact
  # headers was 55-70% of each test file's compile time.
  if(NOT CONTACTCAL_TEST_PCH)
    set(CONTACTCAL_TEST_PCH ${name} PARENT_SCOPE)
    target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <Eigen/Dense> <filesystem> <fstream>
      <sstream> <iostream> <contactcal/contact/contact_model.h> <contactcal/contact/parameter_set.h>
      <contactcal/experiments/integrator.h> <contactcal/data/parameter_file.h>)
  else()
    target_precompile_headers(${name} REUSE_FROM ${CONTACTCAL_TEST_PCH})
  endif()
endfunction()

contactcal_test(materials_test)
contactcal_test(geometry_kinematics_test)
contactcal_test(normal_test)
contactcal_test(adhesion_test)
contactcal_test(sliding_test)
contactcal_test(rolling_torsion_test)
contactcal_test(sinter_test)
contactcal_test(parameters_test)
contactcal_test(contact_model_test)
contactcal_test(pack_test)
# With the bed's pack options, so that the AVX path of the packs' transposes and arithmetic is
# tested directly (the sanitizer build, whose options are empty, tests the portable path).
# Its own flags, so not the other tests' precompiled header (GCC would refuse it with a warning).
# And at -O3, as bed.cpp is built: Pack.PackOptionsRoundTheOneContactLawAsTheBaselineBuild checks
# that this code rounds as the baseline build's, and at -O1 GCC fuses no product and sum anyway.
if(CONTACTCAL_PACK_OPTIONS)
  target_compile_options(pack_test PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O3>
                         ${CONTACTCAL_PACK_OPTIONS})
  set_target_properties(pack_test PROPERTIES DISABLE_PRECOMPILE_HEADERS ON)
endif()
contactcal_test(integrator_test)
contactcal_test(impact_test)
contactcal_test(parameter_file_test)
contactcal_test(atomic_file_test)
contactcal_test(cli_test COST 80)
add_dependencies(cli_test calibrate generate_datasets)
contactcal_test(indent_test)
contactcal_test(pull_off_test)
contactcal_test(friction_loop_test)
contactcal_test(rolling_test)
contactcal_test(rail_test)
contactcal_test(sinter_protocol_test)
contactcal_test(units_test)
contactcal_test(table_test)
contactcal_test(fit_test)
contactcal_test(export_test COST 40)
contactcal_test(campaign_test)
contactcal_test(bed_test COST 70)
# stream_record.h, the drift's non-temporal stores, is private to dem/.
target_include_directories(bed_test PRIVATE ${CMAKE_SOURCE_DIR}/dem/src)
contactcal_test(error_catalogue_test)
add_dependencies(error_catalogue_test calibrate)
# The code compiled with the packs' options (the bed's library, pack_test's object) rounds as the
# baseline build only without fused multiply-adds, which GCC 12 forms despite -ffp-contract=off
# (tests/no_fused_multiply_add.sh). 0 of them expected: Bed.PackedPairLoopGivesTheOneContactLoopsBed
# failed by 1.7e-19 m when two had crept into the bed, and pack_test's own comparisons were blind
# to 24 in the kinematics, which both of their sides computed in that object.
if(CMAKE_OBJDUMP)
  add_test(NAME Build.PackedObjectsHoldNoFusedMultiplyAdd
           COMMAND ${CMAKE_SOURCE_DIR}/tests/no_fused_multiply_add.sh ${CMAKE_OBJDUMP}
                   $<TARGET_FILE:contactcal_dem> $<TARGET_OBJECTS:pack_test>)
endif()
