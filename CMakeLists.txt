cmake_minimum_required(VERSION 3.17)
project(gearSPH VERSION 0.1 LANGUAGES CXX)

# Release by default: a solver built without optimisation is 10x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
add_compile_options(-Wall -Wextra)

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.71 REQUIRED COMPONENTS program_options)

# The project root, so that #includeEtc finds etc/ from any build folder.
set(GEARSPH_PROJECT_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# -DGEARSPH_FUZZ=ON (with clang; tests/fuzz/run does it): the library with
# sanitizers and libFuzzer's coverage, and only the fuzz targets.
option(GEARSPH_FUZZ "build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(GEARSPH_FUZZ)
  add_compile_options(-g -fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(libsrc)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(libsrc)
add_subdirectory(applications)
include(tests/validation/checkers.cmake)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
