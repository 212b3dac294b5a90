<!-- Benchmark: bullet_sim (lockstep, as fast as possible, no camera) + the controller + a probe that prints
     `BENCH control.lockstep rtf=` and ends the launch. Started by hexapod_control_bench. -->
<launch>
  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find hexapod_description)/urdf/hexapod.urdf"/>
  <include file="$(find hexapod_sim)/launch/sim.launch">
    <arg name="lockstep" value="true"/>
    <arg name="real_time" value="false"/>
    <arg name="camera" value="false"/>
  </include>
  <include file="$(find hexapod_control)/launch/control.launch"/>
  <node pkg="hexapod_control" type="hexapod_control_lockstep_probe" name="lockstep_probe" output="screen" required="true"/>
</launch>
