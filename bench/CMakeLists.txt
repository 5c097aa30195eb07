add_executable(contact_bench contact_bench.cpp)
# As the bed's pair loop is built (top-level CMakeLists.txt, CONTACTCAL_AVX2).
target_compile_options(contact_bench PRIVATE ${CONTACTCAL_PACK_OPTIONS})
target_link_libraries(contact_bench PRIVATE contactcal_experiments benchmark::benchmark benchmark::benchmark_main)
add_executable(protocol_bench protocol_bench.cpp)
target_link_libraries(protocol_bench PRIVATE contactcal_experiments contactcal_data benchmark::benchmark
                      benchmark::benchmark_main)
target_compile_definitions(protocol_bench PRIVATE CONTACTCAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(fit_bench fit_bench.cpp)
target_link_libraries(fit_bench PRIVATE contactcal_fit benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(fit_bench PRIVATE CONTACTCAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(bed_bench bed_bench.cpp)
target_link_libraries(bed_bench PRIVATE contactcal_dem)
target_compile_definitions(bed_bench PRIVATE CONTACTCAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
