<!-- Benchmark: bullet_sim (lockstep, as fast as possible, no camera) and the controller in one nodelet manager,
     as in the stack, + a probe that prints `BENCH control.lockstep rtf=` and ends the launch. Started by
     closed_loop_bench, twice: as is, and with manager:='' (the simulator in its own process, the loop over
     TCP), bench_name:=control.lockstep.tcp. -->
<launch>
  <arg name="manager" default="lockstep_manager"/>
  <arg name="sim_seconds" default="20"/>  <!-- timed walking span, after a 3 s stand-up -->
  <arg name="bench_name" default="control.lockstep.nodelets"/>
  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find hexapod_description)/urdf/hexapod.urdf"/>
  <node pkg="nodelet" type="nodelet" name="lockstep_manager" args="manager" output="screen" required="true"/>
  <include file="$(find hexapod_sim)/launch/sim.launch">
    <arg name="lockstep" value="true"/>
    <arg name="real_time" value="false"/>
    <arg name="camera" value="false"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>
  <include file="$(find hexapod_control)/launch/control.launch">
    <arg name="manager" value="lockstep_manager"/>
  </include>
  <node pkg="hexapod_integration" type="lockstep_probe" name="lockstep_probe" output="screen" required="true">
    <param name="sim_seconds" value="$(arg sim_seconds)"/>
    <param name="bench_name" value="$(arg bench_name)"/>
  </node>
</launch>
