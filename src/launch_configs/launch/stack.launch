<launch>
  <!-- The full stack on the simulator: bullet_sim, robot_state_publisher, the controller, and (unless
       blind) perception + the foothold planner, all nodelets in one manager (the simulator's /low_state,
       /joint_command and depth cloud pass between them as pointers).
       The robot runs on what it senses: the controller's state estimator publishes TF odom -> base_link and
       /odometry, which the controller, perception and the planner use; the simulator's truth stays on
       /ground_truth/* (odom, foot_contacts) for metrics and tests, and is not on TF. -->
  <arg name="terrain" default="$(find hexapod_sim)/config/terrains/strips.yaml"/>  <!-- a terrain file -->
  <arg name="blind" default="false"/>          <!-- true: planner off, the controller walks on Eq. 3 footholds -->
  <!-- the simulator's sensor and actuator model (bullet_sim ~sensors/profile, hexapod_sim/config/sim.yaml):
       realistic (IMU noise and bias, quantised encoders, torque noise, actuator lag and friction) or ideal
       (exact sensors and actuators, for regression tests) -->
  <arg name="sensor_profile" default="realistic"/>
  <arg name="sensor_seed" default="1"/>        <!-- the sensor model's noise and bias draws -->
  <arg name="planner_solver" default=""/>      <!-- lbfgs | lm; empty: planner.yaml's -->
  <arg name="max_adjustment" default="0"/>     <!-- [m] Delta h_lim of each foothold request; 0: the planner's -->
  <arg name="perception" default="$(eval not arg('blind'))"/>
  <arg name="lockstep" default="true"/>
  <!-- lockstep: at most this many times real time (0: as fast as the controller answers). Perception and the
       planner run asynchronously, on wall time; at 1x they see the camera rate and latencies of the robot.
       Faster, their answers come later in sim time (plans up to 90 ms into a 300 ms swing uncapped) and the
       optimised walk slips more (docs/experiment.md). Blind, nothing is asynchronous: no cap. -->
  <arg name="max_real_time_factor" default="$(eval 1.0 if arg('perception') else 0.0)"/>
  <arg name="rviz" default="false"/>
  <arg name="camera" default="true"/>
  <arg name="manager" default="stack_manager"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find hexapod_description)/urdf/hexapod.urdf"/>

  <include file="$(find hexapod_sim)/launch/sim.launch">
    <arg name="terrain_file" value="$(arg terrain)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <!-- lockstep runs as fast as the controller answers (up to max_real_time_factor); free-running is
         throttled to real time -->
    <arg name="real_time" value="$(eval not arg('lockstep') or float(arg('max_real_time_factor')) > 0)"/>
    <arg name="real_time_factor" value="$(eval float(arg('max_real_time_factor')) if arg('lockstep') and float(arg('max_real_time_factor')) > 0 else 1.0)"/>
    <arg name="camera" value="$(arg camera)"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>
  <!-- after sim.launch's rosparam load of sim.yaml, so that it overrides the file's default -->
  <param name="bullet_sim/sensors/profile" value="$(arg sensor_profile)"/>
  <param name="bullet_sim/sensors/seed" value="$(arg sensor_seed)"/>
  <param name="tripod_controller/node/max_adjustment" value="$(arg max_adjustment)"/>
  <param if="$(eval planner_solver != '')" name="foothold_planner/solver" value="$(arg planner_solver)"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <param name="publish_frequency" value="50"/>
  </node>

  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" required="true">
    <param name="num_worker_threads" value="4"/>
  </node>
  <include file="$(find hexapod_control)/launch/control.launch">
    <arg name="manager" value="$(arg manager)"/>
  </include>
  <include if="$(arg perception)" file="$(find hexapod_perception)/launch/perception.launch">
    <arg name="manager" value="$(arg manager)"/>
  </include>
  <include unless="$(arg blind)" file="$(find hexapod_planner)/launch/planner.launch">
    <arg name="manager" value="$(arg manager)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find launch_configs)/rviz/stack.rviz"/>
</launch>
