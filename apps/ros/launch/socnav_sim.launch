<!-- A socnav scenario as a robot, driven by a policy file:
       ROS_PACKAGE_PATH=build/ros roslaunch socnav socnav_sim.launch policy:=$PWD/policy.socnav
     The simulator takes the robot (platform, camera mount) and the camera (field of view,
     depth range, crop) from the policy file; the launch ends with the episode, or when a
     node stops on an error (docs/deployment.md, "Running on ROS 1"). -->
<launch>
  <arg name="policy"/>
  <arg name="scenario" default="passing"/>
  <arg name="seed" default="-1"/>
  <!-- empty: the policy's own; another is refused -->
  <arg name="platform" default=""/>
  <!-- sim seconds per wall second; other than 1 the simulator publishes /clock -->
  <arg name="speedup" default="1.0"/>
  <param name="/use_sim_time" value="$(eval float(arg('speedup')) != 1.0)"/>

  <node pkg="socnav" type="socnav_sim" name="socnav_sim" output="screen" required="true">
    <param name="policy" value="$(arg policy)"/>
    <param name="scenario" value="$(arg scenario)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="platform" value="$(arg platform)"/>
    <param name="speedup" value="$(arg speedup)"/>
  </node>
  <node pkg="socnav" type="socnav_navigator" name="socnav_navigator" output="screen" required="true">
    <param name="policy" value="$(arg policy)"/>
    <!-- the simulator renders the policy's own camera height -->
    <param name="camera_height_from_policy" value="true"/>
    <param name="rate_hz" value="15.0"/>
  </node>
</launch>
