<launch>
  <!-- The robot model in rviz, standing in its nominal stance (no simulator needed). -->
  <arg name="rviz" default="true"/>
  <arg name="rviz_config" default="$(find hexapod_description)/rviz/display.rviz"/>
  <param name="robot_description" textfile="$(find hexapod_description)/urdf/hexapod.urdf"/>
  <node pkg="hexapod_description" type="stance_joint_state_publisher" name="stance_joint_state_publisher">
    <param name="robot_yaml" value="$(find hexapod_description)/config/robot.yaml"/>
    <!-- rviz's fixed frame is odom: put the body at the nominal standing height above it -->
    <param name="odom_body_height" value="0.25"/>
  </node>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
