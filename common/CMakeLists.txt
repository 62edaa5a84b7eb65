# swirl_core: the pure core. Eigen, SuiteSparse's LDL and AMD (the harmonic field's sparse factorization and the
# ordering of its small pieces) and yaml-cpp (the scenario loader) only: no DDS, no FCL, no threads, no clocks.
# Time is passed in.
find_library(LDL_LIBRARY ldl REQUIRED)
find_library(AMD_LIBRARY amd REQUIRED)
find_path(LDL_INCLUDE_DIR suitesparse/ldl.h REQUIRED)
add_library(swirl_core
  src/geometry.cpp
  src/shape.cpp
  src/fields.cpp
  src/controller.cpp
  src/safety.cpp
  src/faults.cpp
  src/stillness.cpp
  src/yielding.cpp
  src/dynamics.cpp
  src/agent_memory.cpp
  src/campaign.cpp
  src/scenario.cpp
  src/scenario_checks.cpp
  src/agent_flags.cpp
  src/sensing.cpp
  src/world_model.cpp
  src/simulator.cpp
  src/harmonic.cpp
  src/multigrid.cpp
  src/grid_laplacian.cpp
  src/planner.cpp
  src/validation.cpp
  src/generators.cpp
)
target_include_directories(swirl_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_include_directories(swirl_core SYSTEM PRIVATE ${LDL_INCLUDE_DIR})
target_link_libraries(swirl_core PUBLIC Eigen3::Eigen PRIVATE yaml-cpp ${LDL_LIBRARY} ${AMD_LIBRARY} $<BUILD_INTERFACE:swirl_warnings>)
set_target_properties(swirl_core PROPERTIES EXPORT_NAME core)
add_library(swirl::core ALIAS swirl_core)

# swirl_run: the run directory (trajectories.csv, summary.json). File output only.
add_library(swirl_run src/recorder.cpp)
target_include_directories(swirl_run PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(swirl_run PUBLIC swirl_core PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:swirl_warnings>)
set_target_properties(swirl_run PROPERTIES EXPORT_NAME run)
add_library(swirl::run ALIAS swirl_run)

# swirl_cli: what every swirl program's main shares (checks that name the flag and the value, exit statuses).
add_library(swirl_cli INTERFACE)
target_include_directories(swirl_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(swirl_cli INTERFACE swirl_core CLI11::CLI11)

# The Python module `swirl` (docs/python.md): a thin pybind11 binding of swirl_core and swirl_run.
if(SWIRL_BUILD_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(swirl_python python/swirl_module.cpp)
  set_target_properties(swirl_python PROPERTIES OUTPUT_NAME swirl LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
  target_link_libraries(swirl_python PRIVATE swirl_core swirl_run swirl_warnings)
  install(TARGETS swirl_python LIBRARY DESTINATION lib/python3/dist-packages COMPONENT python)
endif()

# Installed: the headers, the two libraries and a CMake package, so that another project can
# find_package(swirl) and link swirl::core (docs/install.md).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/swirl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS swirl_core swirl_run EXPORT swirlTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT swirlTargets NAMESPACE swirl:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swirl)
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/swirlConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/swirlConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swirl)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/swirlConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/swirlConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/swirlConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swirl)
