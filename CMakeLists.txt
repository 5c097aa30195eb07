cmake_minimum_required(VERSION 3.25)
project(contactcal VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CONTACTCAL_WERROR "Treat warnings as errors (on in CI)" OFF)
if(DEFINED ENV{CI})
  set(CONTACTCAL_WERROR ON)
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CONTACTCAL_WERROR)
  add_compile_options(-Werror)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(GSL REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_path(FCCP_INCLUDE_DIR libfccp/csv.h REQUIRED)

configure_file(${CMAKE_SOURCE_DIR}/cli/version.h.in ${CMAKE_BINARY_DIR}/generated/contactcal/version.h @ONLY)

add_subdirectory(contact)
add_subdirectory(experiments)
add_subdirectory(data)
add_subdirectory(fit)

option(CONTACTCAL_FUZZ "Build the libFuzzer targets only (clang; scripts/fuzz.sh)" OFF)
if(CONTACTCAL_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

add_subdirectory(dem)
add_subdirectory(cli)
add_subdirectory(tools)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
