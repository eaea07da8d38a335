<!-- A socnav scenario as a robot, driven by a policy file:
       ROS_PACKAGE_PATH=build/ros roslaunch socnav socnav_sim.launch policy:=$PWD/policy.socnav
     then `rviz -f odom` (docs/deployment.md, "Running on ROS 1"). -->
<launch>
  <arg name="policy"/>
  <arg name="scenario" default="passing"/>
  <arg name="seed" default="-1"/>
  <arg name="platform" default="turtlebot3_waffle"/>
  <!-- the platform's camera height: the navigator refuses a policy trained for another -->
  <arg name="camera_height_m" default="0.104"/>
  <!-- sim seconds per wall second; other than 1 the simulator publishes /clock -->
  <arg name="speedup" default="1.0"/>
  <param name="/use_sim_time" value="$(eval float(arg('speedup')) != 1.0)"/>

  <node pkg="socnav" type="socnav_sim" name="socnav_sim" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="platform" value="$(arg platform)"/>
    <param name="speedup" value="$(arg speedup)"/>
  </node>
  <node pkg="socnav" type="socnav_navigator" name="socnav_navigator" output="screen">
    <param name="policy" value="$(arg policy)"/>
    <param name="camera_height_m" value="$(arg camera_height_m)"/>
    <param name="rate_hz" value="15.0"/>
  </node>
</launch>
