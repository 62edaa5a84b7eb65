# Benchmarks: run by bench/run (not timed tests).
add_executable(swirl_pingpong pingpong.cpp)
target_link_libraries(swirl_pingpong PRIVATE swirl_wire CLI11::CLI11 swirl_warnings)

add_executable(swirl_bench_harmonic harmonic.cpp)
# METIS only for the comparison of orderings (the solver itself uses AMD).
find_library(METIS_LIBRARY metis REQUIRED)
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
target_include_directories(swirl_bench_harmonic PRIVATE ${METIS_INCLUDE_DIR})
target_link_libraries(swirl_bench_harmonic PRIVATE swirl_core ${METIS_LIBRARY} swirl_warnings)

find_package(benchmark REQUIRED)
add_executable(swirl_bench_world world_step.cpp)
target_link_libraries(swirl_bench_world PRIVATE swirl_proximity benchmark::benchmark swirl_warnings)
