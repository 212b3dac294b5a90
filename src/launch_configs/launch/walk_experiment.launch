<launch>
  <!-- One run of the paper's experiment: the stack plus the walk_experiment driver/recorder, which ends
       the launch when the run is over. -->
  <arg name="terrain" default="$(find hexapod_sim)/config/terrains/strips.yaml"/>
  <arg name="blind" default="false"/>
  <arg name="sensor_profile" default="realistic"/>  <!-- realistic | ideal: the simulator's sensor model -->
  <arg name="perception" default="$(eval not arg('blind'))"/>
  <arg name="rviz" default="false"/>
  <arg name="lockstep" default="true"/>
  <arg name="max_real_time_factor" default="$(eval 1.0 if arg('perception') else 0.0)"/>
  <arg name="output" default="$(env PWD)/walk_experiment.json"/>
  <arg name="label" default=""/>
  <arg name="speed" default="0.15"/>
  <arg name="distance" default="2.0"/>
  <arg name="timeout" default="90"/>

  <include file="$(find launch_configs)/launch/stack.launch">
    <arg name="terrain" value="$(arg terrain)"/>
    <arg name="blind" value="$(arg blind)"/>
    <arg name="sensor_profile" value="$(arg sensor_profile)"/>
    <arg name="perception" value="$(arg perception)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="max_real_time_factor" value="$(arg max_real_time_factor)"/>
  </include>
  <node pkg="launch_configs" type="walk_experiment" name="walk_experiment" required="true" output="screen">
    <param name="terrain" value="$(arg terrain)"/>
    <param name="output" value="$(arg output)"/>
    <param name="sensor_profile" value="$(arg sensor_profile)"/>
    <param name="label" value="$(arg label)"/>
    <param name="speed" value="$(arg speed)"/>
    <param name="distance" value="$(arg distance)"/>
    <param name="timeout" value="$(arg timeout)"/>
  </node>
</launch>
