find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests of the pure core: milliseconds, no processes.
add_executable(swirl_unit_tests
  unit/test_geometry.cpp
  unit/test_shape.cpp
  unit/test_fields.cpp
  unit/test_controller.cpp
  unit/test_safety.cpp
  unit/test_stillness.cpp
  unit/test_yielding.cpp
  unit/test_dynamics.cpp
  unit/test_sensing.cpp
  unit/test_scenario.cpp
  unit/test_agent_flags.cpp
  unit/test_world_model.cpp
  unit/test_simulator.cpp
  unit/test_harmonic.cpp
  unit/test_generators.cpp
  unit/test_block_cache.cpp
)
target_link_libraries(swirl_unit_tests PRIVATE swirl_core GTest::gtest_main swirl_warnings)
target_include_directories(swirl_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/common/src)  # internals under test
target_compile_definitions(swirl_unit_tests PRIVATE SWIRL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(swirl_unit_tests PROPERTIES LABELS unit)

# The true shapes' gaps against FCL's narrowphase.
find_package(fcl 0.7 REQUIRED)
add_executable(swirl_fcl_shape_tests world/test_fcl_shapes.cpp)
target_link_libraries(swirl_fcl_shape_tests PRIVATE swirl_fcl_shapes GTest::gtest_main swirl_warnings)
gtest_discover_tests(swirl_fcl_shape_tests PROPERTIES LABELS unit)

# The wire adapter, tested without any transport.
add_executable(swirl_adapter_tests unit/test_adapter.cpp)
target_link_libraries(swirl_adapter_tests PRIVATE swirl_wire GTest::gtest_main swirl_warnings)
gtest_discover_tests(swirl_adapter_tests PROPERTIES LABELS unit)

find_package(Python3 REQUIRED COMPONENTS Interpreter)

# The paper's experiments, run through swirl_sim and judged from the run directory.
set(SWIRL_PAPER_CASES
  case1-swap case2-profiles case2-delta case3-swap-3d case4-triangle-all-cooperative
  case4-triangle-d2-non-cooperative case5-lanes case5-lanes-paper case5-kill-sweep case6-no-circulation case6-circulation
  circle-8 circle-16 circle-32 integrators
  fig8-unknown-clutter case7-swap-unknown-clutter case8-tight-passage case3d-swap-boxes case3d-swap-boxes-unknown still-body-pressed)
foreach(case IN LISTS SWIRL_PAPER_CASES)
  add_test(NAME paper.${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/paper/check_paper_case.py ${case}
      --sim $<TARGET_FILE:swirl_sim> --scenarios ${PROJECT_SOURCE_DIR}/scenarios/paper
      --work ${CMAKE_CURRENT_BINARY_DIR}/paper-runs)
  set_tests_properties(paper.${case} PROPERTIES LABELS paper TIMEOUT 300)
endforeach()

# Robots (scenarios/robots/): every agent arrives, nothing overlaps, every command keeps its model's limits.
foreach(scene double-integrators-3d unicycle-room unicycle-circle-64 carts-road capsule-unicycles-room)
  add_test(NAME robots.${scene}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/robots/check_robot_scene.py
      ${PROJECT_SOURCE_DIR}/scenarios/robots/${scene}.yaml --sim $<TARGET_FILE:swirl_sim>
      --audit $<TARGET_FILE:swirl_audit> --work ${CMAKE_CURRENT_BINARY_DIR}/robot-runs)
  set_tests_properties(robots.${scene} PROPERTIES LABELS robots TIMEOUT 300)
endforeach()

# Bad input through the command line: message and exit status 2.
add_test(NAME cli.bad_input
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_bad_input.py
    --sim $<TARGET_FILE:swirl_sim> --agent $<TARGET_FILE:swirl_agent> --world $<TARGET_FILE:swirl_world>
    --scenario $<TARGET_FILE:swirl_scenario> --audit $<TARGET_FILE:swirl_audit>
    --work ${CMAKE_CURRENT_BINARY_DIR}/cli-runs)
set_tests_properties(cli.bad_input PROPERTIES LABELS cli TIMEOUT 120)

# Real world and agent processes over real Fast DDS on loopback, each test on its own DDS domain.
add_executable(swirl_rogue tools/rogue.cpp)
target_link_libraries(swirl_rogue PRIVATE swirl_wire CLI11::CLI11 swirl_warnings)
set(SWIRL_PROCESS_TESTS
  case1-three-processes lockstep-reproduces-sim case5-nine-processes kill-detected add-mid-run
  agent-before-world overlapping-start-rejected duplicate-id-refused rogue-commands realtime launcher-interrupt agent-leaves case7-processes world-killed agent-frozen lossy-10 lossy-30 agents-killed world-resumed secure-case5
  agent-host multi-host silent-agent lapse-before-start case5-kills run-ends-first nobody-comes
  secure-impersonation announced-differs secure-rejoin absent-noted secure-on-the-wire lease-too-long
  robots-reproduce-sim robot-over-limit refused-while-waiting crash-before-admission)
set(domain 100)
foreach(t IN LISTS SWIRL_PROCESS_TESTS)
  add_test(NAME process.${t}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/process/run_process_test.py ${t}
      --bin ${PROJECT_BINARY_DIR} --root ${PROJECT_SOURCE_DIR} --domain ${domain}
      --work ${CMAKE_CURRENT_BINARY_DIR}/process-runs)
  # One process test at a time: they time leases and deadlines, and one starts 51 processes.
  set_tests_properties(process.${t} PROPERTIES LABELS process TIMEOUT 300 SKIP_RETURN_CODE 77
    RESOURCE_LOCK swirl_processes)
  math(EXPR domain "${domain} + 1")
endforeach()

# A process test that cannot run here is skipped, and fails instead under CI (SWIRL_REQUIRE_ALL_TESTS=1).
add_test(NAME process.skips-fail-under-ci
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/process/check_skips.py --bin ${PROJECT_BINARY_DIR}
    --root ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/skip-runs)
set_tests_properties(process.skips-fail-under-ci PROPERTIES LABELS process TIMEOUT 300)

# The pictures (scripts/plot, Debian's matplotlib).
add_test(NAME pictures.frames_and_plots
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plots/check_pictures.py --sim $<TARGET_FILE:swirl_sim>
    --root ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/picture-runs)
set_tests_properties(pictures.frames_and_plots PROPERTIES LABELS pictures TIMEOUT 300)

# The ROS 2 mirror, read across vendors: world --ros2 (Fast DDS) against a Cyclone DDS reader of the same IDL.
find_package(CycloneDDS REQUIRED)
enable_language(C)
idlc_generate(TARGET swirl_ros2_idl_c FILES ${PROJECT_SOURCE_DIR}/idl/ros2/ros2_mirror.idl
  WARNINGS no-implicit-extensibility)
add_executable(swirl_ros2_echo ros2/ros2_echo.c)
target_link_libraries(swirl_ros2_echo PRIVATE swirl_ros2_idl_c CycloneDDS::ddsc swirl_warnings)
add_test(NAME ros2.mirror_cross_vendor
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/ros2/check_ros2_mirror.py
    --bin ${PROJECT_BINARY_DIR} --echo $<TARGET_FILE:swirl_ros2_echo> --root ${PROJECT_SOURCE_DIR}
    --domain ${domain} --work ${CMAKE_CURRENT_BINARY_DIR}/ros2-runs)
set_tests_properties(ros2.mirror_cross_vendor PROPERTIES LABELS ros2 TIMEOUT 180 RESOURCE_LOCK swirl_processes)
math(EXPR domain "${domain} + 1")

# A stranger's agent on Cyclone DDS, from docs/interface.md and swirl.idl alone: it joins, arrives, leaves and is
# refused as documented.
idlc_generate(TARGET swirl_idl_c FILES ${PROJECT_SOURCE_DIR}/idl/swirl.idl WARNINGS no-implicit-extensibility)
add_executable(swirl_cyclone_agent cyclone/cyclone_agent.c)
target_link_libraries(swirl_cyclone_agent PRIVATE swirl_idl_c CycloneDDS::ddsc m swirl_warnings)
add_test(NAME cyclone.agent
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cyclone/check_cyclone_agent.py
    --bin ${PROJECT_BINARY_DIR} --agent $<TARGET_FILE:swirl_cyclone_agent> --domain ${domain}
    --work ${CMAKE_CURRENT_BINARY_DIR}/cyclone-runs)
set_tests_properties(cyclone.agent PROPERTIES LABELS cyclone TIMEOUT 300 RESOURCE_LOCK swirl_processes)
math(EXPR domain "${domain} + 1")

# The Python module, with pytest (Debian's python3-pytest), as a notebook user would use it.
if(SWIRL_BUILD_PYTHON)
  add_test(NAME python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SWIRL_ROOT=${PROJECT_SOURCE_DIR};SWIRL_SIM=$<TARGET_FILE:swirl_sim>")
endif()

# cmake --install, then a tiny project that does find_package(swirl) and links swirl::core.
add_test(NAME install.consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/install-check)
set_tests_properties(install.consumer PROPERTIES LABELS install TIMEOUT 300)
# The core alone: -DSWIRL_CORE_ONLY=ON configures and builds with Fast DDS and FCL out of reach, and installs.
add_test(NAME install.core-only
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/check_core_only.sh ${PROJECT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/core-only-check)
set_tests_properties(install.core-only PROPERTIES LABELS install TIMEOUT 900 PROCESSORS 2)

# The replay page in headless Chromium (Debian's chromium, driven over the DevTools protocol).
add_test(NAME web.replay
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/web/check_replay.py --sim $<TARGET_FILE:swirl_sim>
    --root ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/web-replay)
set_tests_properties(web.replay PROPERTIES LABELS web TIMEOUT 180)

# The live view in headless Chromium against a live nine-process run (its HTTP port is 18000 + the domain).
add_test(NAME web.live
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/web/check_live.py --bin ${PROJECT_BINARY_DIR}
    --root ${PROJECT_SOURCE_DIR} --domain ${domain} --work ${CMAKE_CURRENT_BINARY_DIR}/web-live)
set_tests_properties(web.live PROPERTIES LABELS web TIMEOUT 240 RESOURCE_LOCK swirl_processes)
math(EXPR domain "${domain} + 1")

# run.record and --record-every / --no-trajectories: the same summary and events whatever is recorded.
add_test(NAME cli.recording
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_recording.py --sim $<TARGET_FILE:swirl_sim>
    --report ${PROJECT_SOURCE_DIR}/scripts/swirl_report --scenario ${PROJECT_SOURCE_DIR}/scenarios/paper/case5-lanes.yaml
    --launch ${PROJECT_SOURCE_DIR}/scripts/launch --bin ${PROJECT_BINARY_DIR} --domain ${domain}
    --work ${CMAKE_CURRENT_BINARY_DIR}/recording-runs)
set_tests_properties(cli.recording PROPERTIES LABELS cli TIMEOUT 300 RESOURCE_LOCK swirl_processes)
math(EXPR domain "${domain} + 1")

# swirl_sim --threads 2: the same run as one thread, to the last bit.
add_test(NAME cli.threads
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_threads.py --sim $<TARGET_FILE:swirl_sim>
    --scenario $<TARGET_FILE:swirl_scenario> --root ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/thread-runs)
set_tests_properties(cli.threads PROPERTIES LABELS cli TIMEOUT 300 PROCESSORS 2)

# swirl_report against the world model's own measures.
add_test(NAME report.metrics
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report/check_report.py --sim $<TARGET_FILE:swirl_sim>
    --scenario $<TARGET_FILE:swirl_scenario> --root ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/report-runs)
set_tests_properties(report.metrics PROPERTIES LABELS report TIMEOUT 300)

# A slice of the campaign: 200 seeded scenes of every kind, with kills and freezes, judged on swirl's promises.
add_test(NAME campaign.slice
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/campaign/check_campaign.py
    --campaign $<TARGET_FILE:swirl_campaign> --sim $<TARGET_FILE:swirl_sim> --work ${CMAKE_CURRENT_BINARY_DIR}/campaign-runs)
set_tests_properties(campaign.slice PROPERTIES LABELS campaign TIMEOUT 900 PROCESSORS 2)
# The same promises for robots: unicycles and double integrators, their arrival rates reported per model, each at
# least 75 % (a floor against regressions; docs/guarantees.md has the rates measured).
add_test(NAME campaign.robots
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/campaign/check_campaign.py
    --campaign $<TARGET_FILE:swirl_campaign> --sim $<TARGET_FILE:swirl_sim> --work ${CMAKE_CURRENT_BINARY_DIR}/campaign-runs
    --models unicycle,double_integrator --seed 3 --scenes 40 --max-agents 60 --min-robot-arrival 0.75)
set_tests_properties(campaign.robots PROPERTIES LABELS campaign TIMEOUT 900 PROCESSORS 2)
# And for capsules and boxes, measured between the true shapes: each shape's arrival rate reported, at least 85 %
# (a floor against regressions; docs/guarantees.md has the rates measured).
add_test(NAME campaign.shapes
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/campaign/check_campaign.py
    --campaign $<TARGET_FILE:swirl_campaign> --sim $<TARGET_FILE:swirl_sim> --work ${CMAKE_CURRENT_BINARY_DIR}/campaign-runs
    --models single_integrator,double_integrator --shapes capsule,box --seed 4 --scenes 40 --max-agents 60
    --min-arrival 0.97 --min-robot-arrival 0.85 --min-shape-arrival 0.85)
set_tests_properties(campaign.shapes PROPERTIES LABELS campaign TIMEOUT 900 PROCESSORS 2)
# And for capsule and box unicycles, whose bodies turn with them: each shape's arrival rate reported, at least 75 %
# (a floor against regressions; docs/guarantees.md has the rates measured).
add_test(NAME campaign.turning-shapes
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/campaign/check_campaign.py
    --campaign $<TARGET_FILE:swirl_campaign> --sim $<TARGET_FILE:swirl_sim> --work ${CMAKE_CURRENT_BINARY_DIR}/campaign-runs
    --models unicycle --shapes capsule,box --seed 5 --scenes 40 --max-agents 60
    --min-robot-arrival 0.75 --min-shape-arrival 0.75)
set_tests_properties(campaign.turning-shapes PROPERTIES LABELS campaign TIMEOUT 900 PROCESSORS 2)

# Progress lines on a terminal only.
add_test(NAME cli.progress
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_progress.py --sim $<TARGET_FILE:swirl_sim>
    --scenario $<TARGET_FILE:swirl_scenario> --work ${CMAKE_CURRENT_BINARY_DIR}/progress-runs)
set_tests_properties(cli.progress PROPERTIES LABELS cli TIMEOUT 120)
