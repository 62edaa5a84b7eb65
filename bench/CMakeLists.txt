# Benchmarks: run by bench/run (not timed tests).
add_executable(swirl_pingpong pingpong.cpp)
target_link_libraries(swirl_pingpong PRIVATE swirl_wire CLI11::CLI11)
