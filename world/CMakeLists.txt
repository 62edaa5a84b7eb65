# swirl_sim: the in-process simulator (pure core, no DDS, no FCL).
find_package(OpenMP REQUIRED COMPONENTS CXX)
add_executable(swirl_sim sim_main.cpp)
target_link_libraries(swirl_sim PRIVATE swirl_core swirl_run swirl_cli swirl_warnings OpenMP::OpenMP_CXX)

# swirl_campaign: many seeded scenes in-process, judged on swirl's promises (docs/guarantees.md).
find_package(Threads REQUIRED)
add_executable(swirl_campaign campaign_main.cpp)
target_link_libraries(swirl_campaign PRIVATE swirl_core swirl_cli nlohmann_json::nlohmann_json Threads::Threads
  swirl_warnings)

# swirl_scenario: the scene generators and the checks of the paper's conditions.
add_executable(swirl_scenario scenario_main.cpp)
target_link_libraries(swirl_scenario PRIVATE swirl_core swirl_cli swirl_warnings)

install(TARGETS swirl_sim swirl_scenario swirl_campaign RUNTIME DESTINATION bin)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/swirl_report ${PROJECT_SOURCE_DIR}/scripts/swirl_replay DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/swirl_tools DESTINATION share/swirl/python PATTERN __pycache__ EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/scripts/replay_template.html DESTINATION share/swirl)

if(SWIRL_CORE_ONLY)
  return()
endif()

# The FCL proximity engine, behind world/proximity/swirl/proximity.hpp: the only header it exports.
find_package(fcl 0.7 REQUIRED)
# swirl's bodies and obstacles as FCL geometry, for the broadphase and for swirl_audit.
add_library(swirl_fcl_shapes fcl_shapes.cpp)
target_include_directories(swirl_fcl_shapes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/fcl_shapes)
target_link_libraries(swirl_fcl_shapes PUBLIC swirl_core fcl PRIVATE swirl_warnings)
add_library(swirl_proximity fcl_proximity.cpp)
target_include_directories(swirl_proximity PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/proximity)
target_link_libraries(swirl_proximity PUBLIC swirl_core PRIVATE swirl_fcl_shapes fcl swirl_warnings)

# swirl_audit: a recorded run measured again by FCL, between the true shapes.
add_executable(swirl_audit audit_main.cpp)
target_link_libraries(swirl_audit PRIVATE swirl_fcl_shapes swirl_cli nlohmann_json::nlohmann_json swirl_warnings)
install(TARGETS swirl_audit RUNTIME DESTINATION bin)

# The live view's page, embedded in the world (world/live.html).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/live.html SWIRL_LIVE_HTML)
configure_file(live_page.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/live_page.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS live.html)
find_path(HTTPLIB_INCLUDE_DIR httplib.h REQUIRED)
find_library(HTTPLIB_LIBRARY cpp-httplib REQUIRED)

# swirl_world: the world process over Fast DDS.
add_executable(swirl_world world_main.cpp world_node.cpp admission.cpp agent_links.cpp command_inbox.cpp liveness.cpp
  observers.cpp resume.cpp live_view.cpp)
target_include_directories(swirl_world PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${HTTPLIB_INCLUDE_DIR})
target_link_libraries(swirl_world PRIVATE swirl_proximity swirl_wire swirl_run swirl_cli nlohmann_json::nlohmann_json
  ${HTTPLIB_LIBRARY} Threads::Threads swirl_warnings)

install(TARGETS swirl_world RUNTIME DESTINATION bin)
