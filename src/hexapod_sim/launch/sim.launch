<launch>
  <!-- The Bullet simulator. Args: terrain (a name in config/terrains or use terrain_file), lockstep,
       real_time, manager (unused: bullet_sim is a plain node), use_sim_time. -->
  <arg name="terrain" default="flat"/>
  <arg name="terrain_file" default="$(find hexapod_sim)/config/terrains/$(arg terrain).yaml"/>
  <arg name="lockstep" default="false"/>
  <arg name="real_time" default="true"/>
  <arg name="lockstep_timeout" default="1.0"/>
  <arg name="camera" default="true"/>
  <arg name="manager" default="hexapod_sim_manager"/>
  <arg name="use_sim_time" default="true"/>
  <arg name="urdf_path" default="$(find hexapod_description)/urdf/hexapod.urdf"/>
  <arg name="robot_yaml" default="$(find hexapod_description)/config/robot.yaml"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <node pkg="hexapod_sim" type="bullet_sim" name="bullet_sim" output="screen" required="true">
    <rosparam command="load" file="$(find hexapod_sim)/config/sim.yaml"/>
    <param name="terrain" value="$(arg terrain_file)"/>
    <param name="urdf_path" value="$(arg urdf_path)"/>
    <param name="robot_yaml" value="$(arg robot_yaml)"/>
    <param name="mode/lockstep" value="$(arg lockstep)"/>
    <param name="mode/real_time" value="$(arg real_time)"/>
    <param name="mode/lockstep_timeout" value="$(arg lockstep_timeout)"/>
    <param name="camera/enabled" value="$(arg camera)"/>
  </node>
</launch>
