<!-- The policy on a real TurtleBot3: the navigator only, beside the robot's own bringup and
     camera driver (turtlebot3_bringup, realsense_camera for an R200 or realsense2_camera for
     a D435), which publish /odom and the depth frames:
       ROS_PACKAGE_PATH=build/ros roslaunch socnav socnav_turtlebot3.launch policy:=$PWD/waffle.socnav camera:=d435
     then send a goal on /move_base_simple/goal (rviz's 2D Nav Goal). The policy must be
     trained for the Waffle's platform (turtlebot3_waffle): the navigator refuses one made for
     another camera height (docs/deployment.md, "Running on ROS 1"). -->
<launch>
  <arg name="policy"/>
  <!-- r200 (the paper's) or d435 -->
  <arg name="camera" default="r200"/>
  <!-- the camera's height above the floor, metres: 0.104 on the Waffle's mount -->
  <arg name="camera_height_m" default="0.104"/>
  <arg name="depth_topic" default="$(eval '/camera/depth/image_raw' if arg('camera') == 'r200' else '/camera/depth/image_rect_raw')"/>
  <!-- A crop of the depth frame that covers the trained 70 degrees: width 2 fx tan(35 deg),
       height 5/8 of it, centred (a corner of -1). r200: the paper's 400 x 250 of 640 x 480 (fx = 285.6 px);
       d435 at 640 x 480: fx about 385 px (K[0] of /camera/depth/camera_info; change the crop
       if yours differs) gives 539 x 337. -->
  <arg name="crop_width_px" default="$(eval 400 if arg('camera') == 'r200' else 539)"/>
  <arg name="crop_height_px" default="$(eval 250 if arg('camera') == 'r200' else 337)"/>
  <arg name="crop_x_px" default="-1"/>
  <arg name="crop_y_px" default="-1"/>

  <node pkg="socnav" type="socnav_navigator" name="socnav_navigator" output="screen" required="true">
    <param name="policy" value="$(arg policy)"/>
    <param name="camera_height_m" value="$(arg camera_height_m)"/>
    <param name="depth_topic" value="$(arg depth_topic)"/>
    <param name="crop_width_px" value="$(arg crop_width_px)"/>
    <param name="crop_height_px" value="$(arg crop_height_px)"/>
    <param name="crop_x_px" value="$(arg crop_x_px)"/>
    <param name="crop_y_px" value="$(arg crop_y_px)"/>
    <param name="rate_hz" value="15.0"/>
  </node>
</launch>
