add_executable(calibrate main.cpp simulate_command.cpp models_command.cpp)
target_include_directories(calibrate PRIVATE ${CMAKE_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(calibrate PRIVATE contactcal_experiments contactcal_data CLI11::CLI11)
