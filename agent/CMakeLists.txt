add_executable(swirl_agent main.cpp)
target_link_libraries(swirl_agent PRIVATE swirl_wire swirl_cli swirl_warnings)
install(TARGETS swirl_agent RUNTIME DESTINATION bin)
