# The many-particle bed: uses contact/ for every law and data/ for files; OpenMP force loops.
find_package(OpenMP REQUIRED)
add_library(contactcal_dem src/bed.cpp src/stages.cpp)
target_include_directories(contactcal_dem PUBLIC include)
target_link_libraries(contactcal_dem PUBLIC contactcal_contact contactcal_data OpenMP::OpenMP_CXX)
if(CONTACTCAL_SANITIZE)
  # ASan poisons and unpoisons every Eigen temporary of the force loops as it leaves scope: the
  # bed ran 5.6x slower with that check (0.08 against 0.47 M particle-steps/s), and the sanitizer
  # run's bed tests could not fit CI. The laws keep the check in their own tests and protocols.
  target_compile_options(contactcal_dem PRIVATE -fno-sanitize-address-use-after-scope)
endif()
