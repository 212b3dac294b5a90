<!-- The tripod controller nodelet. Args: manager (load into an existing nodelet manager; empty: start our
     own named hexapod_control_manager), use_sim_time. Parameters from config/control.yaml. -->
<launch>
  <arg name="manager" default=""/>
  <arg name="use_sim_time" default="true"/>
  <arg name="urdf_path" default=""/>  <!-- empty: /robot_description -->
  <arg name="robot_yaml" default="$(find hexapod_description)/config/robot.yaml"/>
  <arg name="config" default="$(find hexapod_control)/config/control.yaml"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <arg name="own_manager" value="$(eval manager == '')"/>
  <arg name="manager_name" value="$(eval 'hexapod_control_manager' if manager == '' else manager)"/>
  <node if="$(arg own_manager)" pkg="nodelet" type="nodelet" name="hexapod_control_manager" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="tripod_controller" args="load hexapod_control/TripodControllerNodelet $(arg manager_name)"
        output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="urdf_path" value="$(arg urdf_path)"/>
    <param name="robot_yaml" value="$(arg robot_yaml)"/>
  </node>
</launch>
