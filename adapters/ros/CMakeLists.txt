# The ROS adapter: a ROS-free bridge (message-shaped structs <-> Navigator, staleness, markers as
# plain data; always built and unit-tested) and the roscpp node over it (built when Debian's ROS 1
# packages are found, vendor.cmake). docs/ros.md.
#
# ROS 1's generated message headers do not compile as C++20 (std::allocator<void>::rebind), so
# the files that include ROS headers are C++17 and see only the bridge's C++17 header; the bridge
# itself (and the simulator behind the test robot) are C++20 and link pegnav privately.

add_library(pegnav_ros_bridge STATIC bridge/src/bridge.cpp)
target_include_directories(pegnav_ros_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bridge/include)
target_link_libraries(pegnav_ros_bridge PRIVATE pegnav::nav)
pegnav_warnings(pegnav_ros_bridge)

pegnav_add_tests(ros_bridge_tests
  SOURCES test/bridge_test.cpp
  DEPS pegnav_ros_bridge pegnav::nav pegnav::mapgen pegnav::sim)
if(TARGET ros_bridge_tests)
  target_compile_definitions(ros_bridge_tests PRIVATE PEGNAV_PLUGIN_DIR="${PEGNAV_PLUGIN_DIR}"
    PEGNAV_ROS_TEST_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/test/ros_test.yaml")
endif()

# docs/ros.md shows the launch file the node's test runs, verbatim.
add_test(NAME docs:ros_launch_file_is_shown
         COMMAND ${CMAKE_COMMAND} -DDOC=${PROJECT_SOURCE_DIR}/docs/ros.md
                 -DSNIPPET=${CMAKE_CURRENT_SOURCE_DIR}/launch/pegnav.launch
                 -P ${PROJECT_SOURCE_DIR}/tests/docs/contains.cmake)

if(NOT PEGNAV_ROS_FOUND)
  return()
endif()

add_executable(pegnav_ros_node node/pegnav_ros_node.cpp)
target_link_libraries(pegnav_ros_node PRIVATE pegnav_ros_bridge pegnav_ros1)
set_target_properties(pegnav_ros_node PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
                      CXX_STANDARD 17)
pegnav_warnings(pegnav_ros_node)
install(TARGETS pegnav_ros_node RUNTIME DESTINATION ${PEGNAV_INSTALL_BINDIR})

# A ROS package folder `share/pegnav` (package.xml, launch/, and the node through a link to
# bin/), in the build tree and in the prefix, so that `roslaunch pegnav pegnav.launch` works with
# ROS_PACKAGE_PATH=<build or prefix>/share.
set(_share ${PROJECT_BINARY_DIR}/share/pegnav)
configure_file(package.xml ${_share}/package.xml COPYONLY)
configure_file(launch/pegnav.launch ${_share}/launch/pegnav.launch COPYONLY)
add_custom_command(TARGET pegnav_ros_node POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E create_symlink ../../bin/pegnav_ros_node ${_share}/pegnav_ros_node)
install(FILES package.xml DESTINATION share/pegnav)
install(FILES launch/pegnav.launch DESTINATION share/pegnav/launch)
install(CODE "execute_process(COMMAND \${CMAKE_COMMAND} -E create_symlink ../../bin/pegnav_ros_node
  \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/share/pegnav/pegnav_ros_node)")

if(NOT PEGNAV_BUILD_TESTS)
  return()
endif()

# The simulated robot the test drives the node with: a generated map, the simulator's LiDAR and
# differential drive, integrating /cmd_vel and publishing /scan and /odom.
add_library(pegnav_ros_sim_world STATIC test/sim_world.cpp)
target_include_directories(pegnav_ros_sim_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/test)
target_link_libraries(pegnav_ros_sim_world PUBLIC pegnav_ros_bridge PRIVATE pegnav::mapgen pegnav::sim)
pegnav_warnings(pegnav_ros_sim_world)
add_executable(pegnav_ros_sim_robot test/sim_robot_node.cpp)
target_link_libraries(pegnav_ros_sim_robot PRIVATE pegnav_ros_sim_world pegnav_ros1)
set_target_properties(pegnav_ros_sim_robot PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests CXX_STANDARD 17)
pegnav_warnings(pegnav_ros_sim_robot)

# The node against a real master (test/ros_node_test.sh): the pose from /odom, from TF, and
# with the map on /map as prior knowledge.
if(PEGNAV_ROSMASTER AND PEGNAV_ROSLAUNCH)
  foreach(_mode odom tf map map_extent)
    add_test(NAME ros:node_against_master_${_mode}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/ros_node_test.sh
                     ${PEGNAV_ROSLAUNCH} $<TARGET_FILE:pegnav_ros_sim_robot>
                     ${PEGNAV_ROSMASTER} ${CMAKE_CURRENT_SOURCE_DIR}/test/ros_test.yaml
                     ${PROJECT_BINARY_DIR}/share ${_mode})
    set_tests_properties(ros:node_against_master_${_mode} PROPERTIES
      ENVIRONMENT "PEGNAV_PLUGIN_PATH=" LABELS ros TIMEOUT 120 PROCESSORS 2)
  endforeach()
endif()
