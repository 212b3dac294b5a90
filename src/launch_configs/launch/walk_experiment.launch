<launch>
  <!-- One run of the paper's experiment, ended when the run is over.
       clock:=sim (default): the deterministic lockstep mode. The simulator, the controller, and unless blind
         the camera, the mapper and the planner run in one process (deterministic_walk) on the simulated
         timeline: maps and plans are used at stamp + latency (config/timeline.yaml), the loop waits for a
         result that is due. The same terrain, seed and settings give the same JSON bit for bit (apart from
         its "wall" keys), at several times real time.
       clock:=wall: the ROS stack of stack.launch (nodelets, perception and planning asynchronous on wall time,
         lockstep capped at max_real_time_factor) and the walk_experiment recorder: the demo, and the check that
         the deterministic latencies are honest. -->
  <arg name="clock" default="sim"/>
  <arg name="terrain" default="$(find hexapod_sim)/config/terrains/strips.yaml"/>
  <arg name="blind" default="false"/>
  <arg name="sensor_profile" default="realistic"/>  <!-- realistic | ideal: the simulator's sensor model -->
  <arg name="sensor_seed" default="1"/>
  <arg name="perception" default="$(eval not arg('blind'))"/>
  <arg name="rviz" default="false"/>
  <arg name="lockstep" default="true"/>
  <arg name="max_real_time_factor" default="$(eval 1.0 if arg('perception') else 0.0)"/>
  <arg name="output" default="$(env PWD)/walk_experiment.json"/>
  <arg name="label" default=""/>
  <arg name="speed" default="0.15"/>
  <arg name="distance" default="2.0"/>
  <arg name="timeout" default="90"/>
  <arg name="planner_solver" default=""/>   <!-- lbfgs | lm; empty: planner.yaml's -->
  <arg name="max_adjustment" default="0"/>  <!-- [m] Delta h_lim sent with each request; 0: the planner's default -->
  <arg name="map_latency" default=""/>      <!-- [s] clock:=sim; empty: timeline.yaml's -->
  <arg name="plan_latency" default=""/>     <!-- [s] clock:=sim; empty: timeline.yaml's -->

  <group if="$(eval clock == 'sim')">
    <param name="robot_description" textfile="$(find hexapod_description)/urdf/hexapod.urdf"/>
    <node pkg="launch_configs" type="deterministic_walk" name="walk_experiment" required="true" output="screen">
      <rosparam command="load" file="$(find hexapod_sim)/config/sim.yaml" ns="bullet_sim"/>
      <param name="bullet_sim/terrain" value="$(arg terrain)"/>
      <param name="bullet_sim/urdf_path" value="$(find hexapod_description)/urdf/hexapod.urdf"/>
      <param name="bullet_sim/robot_yaml" value="$(find hexapod_description)/config/robot.yaml"/>
      <param name="bullet_sim/sensors/profile" value="$(arg sensor_profile)"/>
      <param name="bullet_sim/sensors/seed" value="$(arg sensor_seed)"/>
      <rosparam command="load" file="$(find hexapod_control)/config/control.yaml" ns="tripod_controller"/>
      <param name="tripod_controller/node/max_adjustment" value="$(arg max_adjustment)"/>
      <rosparam command="load" file="$(find hexapod_perception)/config/perception.yaml" ns="elevation_map"/>
      <rosparam command="load" file="$(find hexapod_planner)/config/planner.yaml" ns="foothold_planner"/>
      <param if="$(eval planner_solver != '')" name="foothold_planner/solver" value="$(arg planner_solver)"/>
      <rosparam command="load" file="$(find launch_configs)/config/timeline.yaml" ns="timeline"/>
      <param if="$(eval map_latency != '')" name="timeline/map_latency" value="$(arg map_latency)"/>
      <param if="$(eval plan_latency != '')" name="timeline/plan_latency" value="$(arg plan_latency)"/>
      <param name="blind" value="$(arg blind)"/>
      <param name="output" value="$(arg output)"/>
      <param name="label" value="$(arg label)"/>
      <param name="speed" value="$(arg speed)"/>
      <param name="distance" value="$(arg distance)"/>
      <param name="timeout" value="$(arg timeout)"/>
    </node>
  </group>

  <group if="$(eval clock == 'wall')">
    <include file="$(find launch_configs)/launch/stack.launch">
      <arg name="terrain" value="$(arg terrain)"/>
      <arg name="blind" value="$(arg blind)"/>
      <arg name="sensor_profile" value="$(arg sensor_profile)"/>
      <arg name="sensor_seed" value="$(arg sensor_seed)"/>
      <arg name="perception" value="$(arg perception)"/>
      <arg name="rviz" value="$(arg rviz)"/>
      <arg name="lockstep" value="$(arg lockstep)"/>
      <arg name="max_real_time_factor" value="$(arg max_real_time_factor)"/>
      <arg name="planner_solver" value="$(arg planner_solver)"/>
      <arg name="max_adjustment" value="$(arg max_adjustment)"/>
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
  </group>
</launch>
