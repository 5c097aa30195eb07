add_library(contactcal_data src/atomic_file.cpp src/parameter_file.cpp src/csv_writer.cpp
            src/units.cpp src/table.cpp src/plot.cpp src/export.cpp)
target_include_directories(contactcal_data SYSTEM PRIVATE ${FCCP_INCLUDE_DIR})
target_include_directories(contactcal_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(contactcal_data PUBLIC contactcal_contact nlohmann_json::nlohmann_json)
