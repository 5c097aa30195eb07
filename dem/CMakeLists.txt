# The many-particle bed: uses contact/ for every law and data/ for files; OpenMP force loops.
find_package(OpenMP REQUIRED)
add_library(contactcal_dem src/bed.cpp src/stages.cpp)
target_include_directories(contactcal_dem PUBLIC include)
target_link_libraries(contactcal_dem PUBLIC contactcal_contact contactcal_data OpenMP::OpenMP_CXX)
