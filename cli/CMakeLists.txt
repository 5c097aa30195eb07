add_executable(calibrate main.cpp simulate_command.cpp models_command.cpp fit_command.cpp run_command.cpp export_command.cpp
               bed_command.cpp)
target_include_directories(calibrate PRIVATE ${CMAKE_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(calibrate PRIVATE contactcal_experiments contactcal_dem contactcal_data contactcal_fit CLI11::CLI11
                      nlohmann_json::nlohmann_json)
target_compile_definitions(calibrate PRIVATE CONTACTCAL_DEFAULT_CAMPAIGN="${CMAKE_SOURCE_DIR}/data/sets/campaign.json")
target_compile_definitions(calibrate PRIVATE CONTACTCAL_BED_PARAMETERS="${CMAKE_SOURCE_DIR}/data/sets/params/polystyrene_sinter.json")
# CLI11 and nlohmann/json are parsed once for the seven command files (5 s each otherwise).
target_precompile_headers(calibrate PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <filesystem> <iostream>
                          <contactcal/contact/contact_model.h> <contactcal/data/parameter_file.h>)
# The command files are glue around the libraries (no hot loop is compiled here): -O1 halves
# the time GCC spends optimising CLI11's inline code in each of them (25 s -> 15 s a file).
target_compile_options(calibrate PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O1>)
