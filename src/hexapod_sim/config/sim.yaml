# bullet_sim parameters (private namespace). Validated at start-up in include/hexapod_sim/ros/params.h.
# urdf_path, robot_yaml and terrain are set by launch/sim.launch.
physics:
  dt: 0.001                  # [s] control/physics tick (1 kHz)
  substeps: 1                # Bullet steps per tick; the actuator PD is re-evaluated at each
  gravity: [0.0, 0.0, -9.81] # [m/s^2]
  foot_friction: 1.0         # sphere feet; Bullet multiplies: mu = foot_friction * ground_friction
  link_friction: 0.5         # every other robot shape
  ground_friction: 0.8       # terrain (unless the terrain file sets `friction`)
  solver_iterations: 50
  linear_damping: 0.0        # Bullet's default multibody damping (0.04) removed
  angular_damping: 0.0
  use_urdf_joint_damping: true  # tau -= damping * qd from the URDF <dynamics>
spawn:
  position: [0.0, 0.0, 0.30] # [m] base_link; z is above the highest terrain under the robot
  yaw: 0.0                   # [rad]
  above_terrain: true
  joint_positions: []        # [rad] joint order; empty: nominal stance below
  stance_reach: 0.24         # [m] foot from the hip yaw axis (stack-wide nominal stance)
  stance_depth: 0.23         # [m] foot centre below the hip
  kp: 150.0                  # [N m/rad] hold gains until the first /joint_command
  kd: 3.0                    # [N m s/rad]
command:                     # /joint_command messages beyond these are rejected and counted
  max_kp: 2000.0
  max_kd: 50.0
  max_effort_factor: 2.0     # |effort| <= factor x URDF effort limit
mode:
  lockstep: false            # true: tick k+1 waits for the JointCommand with tick = k
  lockstep_timeout: 1.0      # [s] wall time, then the tick goes ahead holding the last command
  real_time: true            # free-running: pace at real_time_factor x real time (false: as fast as possible);
                             # lockstep: at most real_time_factor x real time
  real_time_factor: 1.0
rates:                       # [Hz] in sim time; /low_state and /ground_truth/foot_contacts every tick
  clock: 250.0               # /clock: nodes' ros::Time::now() lags the sensor stamps by < 4 ms; the
                             # controller runs on the /low_state stamps. 1000 costs ~1/3 of the lockstep speed
  joint_states: 200.0        # /joint_states (robot_state_publisher, rviz)
  odom: 200.0                # /ground_truth/odom (and the truth TF with publish_ground_truth_tf)
  imu: 1000.0                # /imu/data
  camera: 30.0
# TF odom -> base_link from the true pose. false on the robot's stack: the state estimator publishes it.
# true only for tests that run perception without a controller.
publish_ground_truth_tf: false
sensors:
  # What /low_state, /joint_states and /imu/data carry. realistic: what a real hexapod measures (the
  # stack's default); ideal: the exact simulator state, ideal actuators (regression tests of the physics).
  # Each value below overrides the profile's default in hexapod_sim/src/sensor_model.cpp (same numbers).
  profile: realistic
  seed: 1                    # draws the IMU biases and every noise sample (runs are reproducible per seed)
  realistic:
    imu:                     # at the base_link origin, base_link axes, one sample per tick (1 kHz)
      gyro_noise_density: 2.4435e-4   # [rad/s/sqrt(Hz)] 0.014 deg/s/sqrt(Hz), Bosch BMI088 datasheet
      accel_noise_density: 1.7162e-3  # [m/s^2/sqrt(Hz)] 175 ug/sqrt(Hz), Bosch BMI088 datasheet
      gyro_bias_max: 5.236e-3         # [rad/s] 0.3 deg/s per axis, constant per run (issue 10)
      gyro_bias_walk: 2.0e-5          # [rad/s/sqrt(s)] Kalibr/VINS-style figure for Bosch BMI0xx parts
      accel_bias_max: 0.02            # [m/s^2] 2 mg residual after a static calibration (raw BMI088: +-20 mg)
      accel_bias_walk: 2.0e-4         # [m/s^2/sqrt(s)] Kalibr/VINS-style figure for Bosch BMI0xx parts
      provides_orientation: false     # a bare MEMS IMU: orientation_covariance[0] = -1 (REP-145)
    encoders:
      bits_per_turn: 14               # 2 pi / 2^14 = 3.8e-4 rad per code (issue 10; AS5047P-class encoder)
      finite_difference_velocity: true  # the driver differentiates its measured angle
      velocity_window_ticks: 4        # (q[k] - q[k-4]) / 4 dt: 0.096 rad/s resolution, 2 ms delay
    effort_noise: 0.02                # 1 sigma, fraction of each joint's effort limit (issue 10: ~2 %)
    foot_switches:                    # a switch in each foot (microswitch or FSR + comparator)
      enabled: true                   # false: /low_state carries none (the controller uses joint torques)
      threshold: 10.0                 # [N] vertical load that presses it
      noise: 2.0                      # [N] 1 sigma on the load it sees
      latency_ticks: 3                # force -> bit: debounce filter + sampling + bus, ~3 ms
    actuators:
      time_constant: 0.003            # [s] first-order torque lag (issue 10: ~3 ms)
      delay_ticks: 1                  # one tick of transport delay (issue 10)
      coulomb_friction: 0.6           # [N m] ~1-1.5 % of the 40/60 N m peak of a low-ratio geared BLDC
                                      # joint (order of magnitude of published QDD friction identification);
                                      # solved implicitly per physics step: holds below, brakes with exactly it
                                      # above (docs/simulator.md)
      viscous_friction: 0.05          # [N m s/rad] same source; the URDF damping (0.1) acts in addition
  ideal:                             # exact truth: no noise, no bias, exact angles and rates, IMU orientation
    imu:
      gyro_noise_density: 0.0
      accel_noise_density: 0.0
      gyro_bias_max: 0.0
      gyro_bias_walk: 0.0
      accel_bias_max: 0.0
      accel_bias_walk: 0.0
      provides_orientation: true
    encoders:
      bits_per_turn: 0                # exact
      finite_difference_velocity: false
      velocity_window_ticks: 1
    effort_noise: 0.0
    foot_switches:                    # exact: pressed from 1 N of vertical load, at once
      enabled: true
      threshold: 1.0
      noise: 0.0
      latency_ticks: 0
    actuators:                        # the torque of Eq. 23 at once, clamped to the URDF limit
      time_constant: 0.0
      delay_ticks: 0
      coulomb_friction: 0.0
      viscous_friction: 0.0
frames:
  odom: odom
  base: base_link
camera:
  enabled: true
  optical_frame: camera_depth_optical_frame
  width: 160
  height: 120
  hfov_deg: 87.0
  min_range: 0.1             # [m] depth z
  max_range: 4.0
  noise_sigma0: 0.001        # [m] sigma(z) = sigma0 + quadratic * z^2
  noise_sigma_quadratic: 0.002
  dropout_probability: 0.01
  see_robot: true            # the legs occlude the ground, as on the real camera
  seed: 1
