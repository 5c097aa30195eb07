include(GoogleTest)

function(contactcal_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE contactcal_experiments contactcal_data contactcal_fit
                        GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CONTACTCAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    CONTACTCAL_CALIBRATE="$<TARGET_FILE:calibrate>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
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
contactcal_test(integrator_test)
contactcal_test(impact_test)
contactcal_test(parameter_file_test)
contactcal_test(atomic_file_test)
contactcal_test(cli_test)
add_dependencies(cli_test calibrate)
