add_library(contactcal_contact src/parameters.cpp src/materials.cpp src/normal.cpp src/contact_model.cpp)
target_include_directories(contactcal_contact PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(contactcal_contact PUBLIC Eigen3::Eigen)
