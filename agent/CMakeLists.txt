add_executable(swirl_agent main.cpp)
target_link_libraries(swirl_agent PRIVATE swirl_wire CLI11::CLI11 swirl_warnings)
target_include_directories(swirl_agent PRIVATE ${PROJECT_SOURCE_DIR}/world)
install(TARGETS swirl_agent RUNTIME DESTINATION bin)
