# The only Ceres-aware module. So far: the ceres::Jet bridge of the templated laws; the fits of
# issue 4 (closed-form and replay) come here.
add_library(contactcal_fit INTERFACE)
target_include_directories(contactcal_fit INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(contactcal_fit INTERFACE contactcal_contact contactcal_experiments
                      contactcal_data Ceres::ceres GSL::gsl)
