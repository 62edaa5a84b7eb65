# A tiny project that uses an installed swirl through its CMake package.
cmake_minimum_required(VERSION 3.22)
project(swirl_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(swirl 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE swirl::core)
