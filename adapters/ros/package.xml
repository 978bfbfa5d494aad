<?xml version="1.0"?>
<!-- Lets roslaunch and rospack find pegnav_ros_node and launch/pegnav.launch (installed into
     <prefix>/share/pegnav; put <prefix>/share on ROS_PACKAGE_PATH). Not a catkin package: pegnav
     builds with plain CMake. -->
<package format="2">
  <name>pegnav</name>
  <version>0.1.0</version>
  <description>Goal-reaching in unknown environments: pegnav's Navigator as a ROS node.</description>
  <maintainer email="nobody@localhost">pegnav</maintainer>
  <license>unspecified</license>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tf2_ros</depend>
</package>
