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
rates:                       # [Hz] in sim time; /low_state and /foot_contacts every tick
  clock: 250.0               # /clock: nodes' ros::Time::now() lags the sensor stamps by < 4 ms; the
                             # controller runs on the /low_state stamps. 1000 costs ~1/3 of the lockstep speed
  joint_states: 200.0        # /joint_states (robot_state_publisher, rviz)
  odom: 200.0                # /ground_truth/odom and TF odom -> base_link
  imu: 1000.0                # /imu/data
  camera: 30.0
imu:
  gyro_noise: 0.0            # [rad/s] standard deviation
  accel_noise: 0.0           # [m/s^2]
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
