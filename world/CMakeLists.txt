# swirl_sim: the in-process simulator (pure core, no DDS, no FCL).
add_executable(swirl_sim sim_main.cpp)
target_link_libraries(swirl_sim PRIVATE swirl_core swirl_run CLI11::CLI11 swirl_warnings)
