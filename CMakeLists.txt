cmake_minimum_required(VERSION 3.22)
project(swirl VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SWIRL_CORE_ONLY "Only the pure core: swirl_core, swirl_run, swirl_sim, swirl_scenario, swirl_campaign and the \
Python module, with none of Fast DDS, fastddsgen, FCL, httplib or the benchmarks' libraries" OFF)
option(SWIRL_BUILD_TESTS "Build the test suite (not with SWIRL_CORE_ONLY)" ON)
option(SWIRL_BUILD_BENCH "Build the benchmarks (not with SWIRL_CORE_ONLY)" ON)
option(SWIRL_BUILD_PYTHON "Build the Python module (pybind11)" ON)
option(SWIRL_FUZZ "Build the libFuzzer targets with clang, ASan and UBSan (scripts/fuzz)" OFF)
if(SWIRL_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()
# Debian's interpreter: it has Debian's NumPy, pytest and matplotlib (scripts/setup), whatever else is on PATH.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
# The static libraries also go into the Python module, a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Warnings for our own targets only (generated and third-party code is not ours).
add_library(swirl_warnings INTERFACE)
target_compile_options(swirl_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

add_subdirectory(common)
if(NOT SWIRL_CORE_ONLY)
  add_subdirectory(idl)
endif()
add_subdirectory(world)  # with SWIRL_CORE_ONLY, only its in-process programs
if(NOT SWIRL_CORE_ONLY)
  add_subdirectory(agent)
  if(SWIRL_BUILD_BENCH)
    add_subdirectory(bench)
  endif()
  if(SWIRL_FUZZ)
    add_subdirectory(tests/fuzz)
  endif()
  if(SWIRL_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
endif()
