# swirl_sim: the in-process simulator (pure core, no DDS, no FCL).
add_executable(swirl_sim sim_main.cpp)
target_link_libraries(swirl_sim PRIVATE swirl_core swirl_run CLI11::CLI11 swirl_warnings)

# The FCL proximity engine, behind world/proximity.hpp.
find_package(fcl 0.7 REQUIRED)
add_library(swirl_proximity fcl_proximity.cpp)
target_include_directories(swirl_proximity PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swirl_proximity PUBLIC swirl_core PRIVATE fcl swirl_warnings)

# swirl_world: the world process over Fast DDS.
add_executable(swirl_world world_main.cpp world_node.cpp)
target_link_libraries(swirl_world PRIVATE swirl_proximity swirl_wire swirl_run CLI11::CLI11 swirl_warnings)

# swirl_scenario: the scene generators and the checks of the paper's conditions.
add_executable(swirl_scenario scenario_main.cpp)
target_link_libraries(swirl_scenario PRIVATE swirl_core CLI11::CLI11 swirl_warnings)

install(TARGETS swirl_sim swirl_world swirl_scenario RUNTIME DESTINATION bin)
