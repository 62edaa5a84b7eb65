# Benchmarks: run by bench/run (not timed tests).
add_executable(swirl_pingpong pingpong.cpp)
target_link_libraries(swirl_pingpong PRIVATE swirl_wire CLI11::CLI11)

add_executable(swirl_bench_harmonic harmonic.cpp)
target_link_libraries(swirl_bench_harmonic PRIVATE swirl_core)

find_package(benchmark REQUIRED)
add_executable(swirl_bench_world world_step.cpp)
target_link_libraries(swirl_bench_world PRIVATE swirl_proximity benchmark::benchmark)
