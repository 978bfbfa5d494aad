<!-- pegnav's navigator as a ROS node (docs/ros.md):
       roslaunch pegnav pegnav.launch config:=/path/to/navigator.yaml
     with ROS_PACKAGE_PATH holding <prefix>/share (or <build>/share in the build tree). -->
<launch>
  <arg name="config" doc="a navigator YAML, the same files as pegnav run (examples/configs/)"/>
  <arg name="overrides" default="" doc="key=value overrides, space-separated (as pegnav run's set)"/>
  <arg name="extent" default="" doc="belief grid min_x min_y max_x max_y (m); empty: from /map, or around the start"/>
  <arg name="resolution" default="0.1" doc="belief cell size (m) when the extent is not from /map"/>
  <arg name="map_frame" default="map"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="use_tf" default="false" doc="pose from the TF map_frame to base_frame instead of /odom"/>
  <arg name="scan" default="/scan"/>
  <arg name="odom" default="/odom"/>
  <arg name="cmd_vel" default="/cmd_vel"/>

  <node pkg="pegnav" type="pegnav_ros_node" name="pegnav" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="overrides" value="$(arg overrides)"/>
    <param name="extent" value="$(arg extent)"/>
    <param name="resolution" value="$(arg resolution)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="use_tf" value="$(arg use_tf)"/>
    <param name="scan_topic" value="$(arg scan)"/>
    <param name="odom_topic" value="$(arg odom)"/>
    <param name="cmd_vel_topic" value="$(arg cmd_vel)"/>
    <param name="scan_timeout" value="0.5"/>
    <param name="odom_timeout" value="0.5"/>
  </node>
</launch>
