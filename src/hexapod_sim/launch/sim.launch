<launch>
  <!-- The Bullet simulator, hexapod_sim/BulletSimNodelet, named bullet_sim. Args: terrain (a name in
       config/terrains, or terrain_file), lockstep, real_time (+ real_time_factor), lockstep_timeout, camera,
       use_sim_time, sensor_profile (realistic | ideal), sensor_seed, publish_ground_truth_tf (the true pose on
       TF odom -> base_link, for tests without a state estimator), and manager: empty runs the simulator standalone in its own process; the name of a
       nodelet manager loads it there (with the controller in the same manager, /low_state and
       /joint_command pass as pointers). -->
  <arg name="terrain" default="flat"/>
  <arg name="terrain_file" default="$(find hexapod_sim)/config/terrains/$(arg terrain).yaml"/>
  <arg name="lockstep" default="false"/>
  <arg name="real_time" default="true"/>
  <arg name="real_time_factor" default="1.0"/>  <!-- with real_time: the pace (free-running) or the cap (lockstep) -->
  <arg name="lockstep_timeout" default="1.0"/>
  <arg name="camera" default="true"/>
  <arg name="manager" default=""/>
  <arg name="sensor_profile" default="realistic"/>
  <arg name="sensor_seed" default="1"/>
  <arg name="publish_ground_truth_tf" default="false"/>
  <arg name="use_sim_time" default="true"/>
  <arg name="urdf_path" default="$(find hexapod_description)/urdf/hexapod.urdf"/>
  <arg name="robot_yaml" default="$(find hexapod_description)/config/robot.yaml"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <node pkg="nodelet" type="nodelet" name="bullet_sim" output="screen" required="true"
        args="$(eval ('standalone hexapod_sim/BulletSimNodelet' if manager == '' else 'load hexapod_sim/BulletSimNodelet ' + manager))">
    <rosparam command="load" file="$(find hexapod_sim)/config/sim.yaml"/>
    <param name="terrain" value="$(arg terrain_file)"/>
    <param name="urdf_path" value="$(arg urdf_path)"/>
    <param name="robot_yaml" value="$(arg robot_yaml)"/>
    <param name="mode/lockstep" value="$(arg lockstep)"/>
    <param name="mode/real_time" value="$(arg real_time)"/>
    <param name="mode/real_time_factor" value="$(arg real_time_factor)"/>
    <param name="mode/lockstep_timeout" value="$(arg lockstep_timeout)"/>
    <param name="camera/enabled" value="$(arg camera)"/>
    <param name="sensors/profile" value="$(arg sensor_profile)"/>
    <param name="sensors/seed" value="$(arg sensor_seed)"/>
    <param name="publish_ground_truth_tf" value="$(arg publish_ground_truth_tf)"/>
  </node>
</launch>
