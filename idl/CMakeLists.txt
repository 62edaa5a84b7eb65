# The wire: swirl.idl compiled by fastddsgen at build time, the adapter between IDL and plain types, and the
# RAII DDS node. Generated at build time (not committed): fastddsgen is a Debian package we install anyway,
# so the code can never drift from the IDL, and no regeneration check is needed.
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(SWIRL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(SWIRL_GEN_SOURCES
  ${SWIRL_GEN_DIR}/swirl/msg/swirl.cxx
  ${SWIRL_GEN_DIR}/swirl/msg/swirlPubSubTypes.cxx)
set(SWIRL_ROS2_GEN_SOURCES
  ${SWIRL_GEN_DIR}/swirl/msg/ros2_mirror.cxx
  ${SWIRL_GEN_DIR}/swirl/msg/ros2_mirrorPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${SWIRL_GEN_SOURCES} ${SWIRL_GEN_DIR}/swirl/msg/swirl.h ${SWIRL_GEN_DIR}/swirl/msg/swirlPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SWIRL_GEN_DIR}/swirl/msg
  COMMAND ${FASTDDSGEN} -replace -d ${SWIRL_GEN_DIR}/swirl/msg ${CMAKE_CURRENT_SOURCE_DIR}/swirl.idl > /dev/null
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/swirl.idl
  COMMENT "fastddsgen swirl.idl")
# The ROS 2 messages of the observer mirror (world --ros2, docs/ros2.md).
add_custom_command(
  OUTPUT ${SWIRL_ROS2_GEN_SOURCES} ${SWIRL_GEN_DIR}/swirl/msg/ros2_mirror.h ${SWIRL_GEN_DIR}/swirl/msg/ros2_mirrorPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SWIRL_GEN_DIR}/swirl/msg
  COMMAND ${FASTDDSGEN} -replace -d ${SWIRL_GEN_DIR}/swirl/msg ${CMAKE_CURRENT_SOURCE_DIR}/ros2/ros2_mirror.idl > /dev/null
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ros2/ros2_mirror.idl
  COMMENT "fastddsgen ros2_mirror.idl")

add_library(swirl_msgs ${SWIRL_GEN_SOURCES} ${SWIRL_ROS2_GEN_SOURCES})
target_include_directories(swirl_msgs PUBLIC ${SWIRL_GEN_DIR} ${SWIRL_GEN_DIR}/swirl/msg)
target_link_libraries(swirl_msgs PUBLIC fastrtps fastcdr)

# adapter.cpp is the one place where IDL types meet plain types; node.cpp is the one place that makes DDS entities.
add_library(swirl_wire wire/adapter.cpp wire/node.cpp)
target_include_directories(swirl_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swirl_wire PUBLIC swirl_core swirl_msgs PRIVATE swirl_warnings)
