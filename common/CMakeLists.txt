# swirl_core: the pure core. Eigen (and yaml-cpp for the scenario loader) only:
# no DDS, no FCL, no threads, no clocks. Time is passed in.
add_library(swirl_core
  src/geometry.cpp
  src/fields.cpp
  src/controller.cpp
  src/scenario.cpp
  src/sensing.cpp
  src/world_model.cpp
  src/simulator.cpp
  src/harmonic.cpp
  src/planner.cpp
  src/validation.cpp
  src/generators.cpp
)
target_include_directories(swirl_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
find_library(METIS_LIBRARY metis REQUIRED)
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
target_include_directories(swirl_core PRIVATE ${METIS_INCLUDE_DIR})
target_link_libraries(swirl_core PUBLIC Eigen3::Eigen PRIVATE yaml-cpp ${METIS_LIBRARY} swirl_warnings)
add_library(swirl::core ALIAS swirl_core)

# swirl_run: the run directory (trajectories.csv, summary.json). File output only.
add_library(swirl_run src/recorder.cpp)
target_link_libraries(swirl_run PUBLIC swirl_core PRIVATE nlohmann_json::nlohmann_json swirl_warnings)
