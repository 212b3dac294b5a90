# hexapod_control/TripodControllerNodelet parameters (private namespace). Defaults = the gains of the
# issue's Bullet spike (docs/control.md). Every value is validated at start-up (ros/params.h).
urdf_path: ""               # empty: /robot_description, else this file
robot_yaml: ""              # empty: $(find hexapod_description)/config/robot.yaml (set by the launch file)

gait:
  swing_duration: 0.3       # T_sw [s]
  stance_duration: 0.3      # T_st [s]
  # lift_off_phase: one cycle phase in [0, 1) per leg; unset = the tripod of robot.yaml's tripod_groups
  # (A lifts off at 0, B at 0.5)
  wait_for_touchdown: true  # next tripod lifts only after the landing one touched down...
  max_touchdown_wait: 0.3   # ... waiting at most this [s]
  hold_after_wait: true     # past the wait with a leg still in the air (its search found no ground within
                            # swing/max_search_depth): hold, with the body stopped, until it lands (safe hold);
                            # false: the next tripod lifts anyway
swing:
  step_height: 0.15         # h_z [m] (strips are 0.12 m)
  search_speed: 1.5         # downward search after the swing [m/s]
  max_search_depth: 0.3     # [m]
  terrain_aware: true       # perceptive mode: the swing clears the terrain heights between lift-off and target
                            # (apex above the highest cell + margin, up first, down over the target); blind
                            # mode (no heights) keeps the Eq. 13 cycloid
  terrain_margin: 0.04      # [m] foot bottom above the highest terrain along the swing, [0, 0.2]
  terrain_max_lift: 0.3     # [m] apex at most this above the higher end point, [0.02, 0.5]
  terrain_sample_step: 0.01 # [m] profile sampling along the swing, (0, 0.1]
  impedance_kp: [300.0, 300.0, 300.0]   # Eq. 15 {L}K_P [N/m]
  impedance_kd: [5.0, 5.0, 5.0]         # Eq. 15 {L}K_D [N s/m]
cbc:
  kp_pos: [100.0, 100.0, 400.0]
  kd_pos: [20.0, 20.0, 40.0]
  kp_att: [400.0, 400.0, 200.0]
  kd_att: [40.0, 40.0, 30.0]
  weights: [1.0, 1.0, 1.0, 10.0, 10.0, 10.0]   # diag(S)
  delta: 0.001
  mu: 0.6
  fz_min: 5.0               # [N]
  fz_max: 250.0             # [N]
  solver: eiquadprog        # or nlopt_slsqp
body:
  body_height: 0.25         # [m] above the ground under the stance feet
  max_accel: 0.5            # command ramp [m/s^2]
  max_yaw_accel: 2.0        # [rad/s^2]
  max_lead: 0.08            # [m]
  max_yaw_lead: 0.2         # [rad]
  height_time_constant: 0.3 # [s]
  follow_terrain: true      # perceptive mode: height, pitch and roll follow the LSQ plane through the support
                            # points and swing targets when it is stairs or a slope (both tests below); on
                            # rough ground the body stays level at the mean stance height
  tilt_min_r2: 0.85         # [-] the plane explains at least this of the targets' height variance, [0, 1] ...
  tilt_min_spread: 0.15     # [m] ... or the six heights spread over at least this (more than a strip: 0.12), [0, 1]
  tilt_min_slope: 0.08      # [-] and the plane is at least this steep (4.6 deg), [0, 2]
  max_tilt: 0.35            # [rad] bound of the commanded roll and pitch, [0, 0.6]
  tilt_time_constant: 0.3   # [s] low-pass of the commanded roll and pitch, [0, 10]
joints:
  swing_kp: 150.0
  swing_kd: 3.0             # >= 6 saturates the knee
  stance_kp: 20.0           # 0 falls, 50 triples the slips
  stance_kd: 1.0
  stand_up_kp: 150.0
  stand_up_kd: 3.0
  damping_kd: 3.0
  torque_limit: 40.0        # [N m]
controller:
  nominal_reach: 0.24       # [m] foot from the hip yaw axis
  stand_up_duration: 2.0    # [s]
  early_touchdown_phase: 0.5
  touchdown_max_speed: 0.1  # [m/s] without foot switches a touchdown also needs the foot stopped (down slower)
  dls_lambda: 0.02          # [m]
  max_vx: 0.3               # [m/s]
  max_vy: 0.2               # [m/s]
  max_yaw_rate: 1.0         # [rad/s]
  stop_delay: 0.2           # [s]
  max_step: 0.2             # Eq. 3 step clamp [m]
  fit_stance_plane_tilt: false
  foothold_guard: true      # perceptive: a swing target (plan or Eq. 3) whose footprint (foot radius + 1 cm) has an
                            # unknown cell or a riser under it moves to the nearest known, flat point
  foothold_max_step: 0.02   # [m] height spread allowed under the foot, [0, 0.5]
  foothold_search_radius: 0.06  # [m] how far the guard looks (rings of 1 cm), [0, 0.3]
contact:                    # touchdown from joint torques: vertical ground force f = -R J^-T tau, low-passed
  force_on: 20.0            # [N] above: contact (a standing foot carries ~57 N; a swinging leg's own
                            #     dynamics stay under 10 N)
  force_off: 10.0           # [N] below (for debounce): no contact
  filter_time_constant: 0.004  # [s] against the torque noise (2 % of the 60 N m limit ~ 6 N of force)
  debounce: 0.02            # [s]
estimator:                  # EKF: IMU + stance-leg kinematics (docs/estimation.md); noise as sim.yaml's
  gyro_noise_density: 2.4e-4   # [rad/s/sqrt(Hz)] BMI088 gyro 0.014 deg/s/sqrt(Hz)
  accel_noise_density: 1.7e-3  # [m/s^2/sqrt(Hz)] BMI088 accelerometer 175 ug/sqrt(Hz)
  gyro_bias_walk: 1.0e-5    # [rad/s^2/sqrt(Hz)]
  accel_bias_walk: 1.0e-4   # [m/s^3/sqrt(Hz)]
  foot_walk: 1.0e-3         # [m/sqrt(s)] stance foot position random walk
  encoder_sigma: 4.0e-4     # [rad] 14-bit quantisation (1.1e-4 rms) plus backlash
  kinematic_sigma: 3.0e-3   # [m] foot position model error (rolling sphere foot, link flex)
  slip_gate: 16.27          # chi^2(3) at 99.9 %: a stance foot beyond it is taken as slipping
  init_duration: 0.5        # [s] standing still at start-up: gyro bias and gravity direction
  init_max_rate: 0.05       # [rad/s] more rotation than this during init restarts it
  imu_timeout: 0.02         # [s] without IMU samples: kinematics only (diagnostics say so)
  initial_gyro_bias_sigma: 5.3e-3   # [rad/s] 0.3 deg/s
  initial_accel_bias_sigma: 0.05    # [m/s^2]
frames:
  odom: odom
  base: base_link
node:
  input: low_state          # low_state: /low_state (encoders, joint torques, IMU of a tick in one message);
                            # sensor_topics: /joint_states + /imu/data of one stamp, for a driver that
                            # publishes the standard topics at the control rate (with bullet_sim: set its
                            # rates/joint_states and rates/imu to 1000). The standard topics carry no foot
                            # switches: contact then comes from the joint torques
  tick_period: 0.001        # [s] sensor_topics: tick counter = stamp / tick_period (the simulator's dt)
  plan_deadline: 0.15       # [s] after the lift-off: later plans are ignored (blind step)
  cmd_vel_timeout: 0.5      # [s] wall: no /cmd_vel for this long while walking -> stop (deadman); 0 = off
  max_adjustment: 0.0       # Delta h_lim sent with each request; <= 0: the planner's default
  use_elevation_map: true   # Eq. 3 heights from /elevation_map when it covers the foothold
  elevation_map_timeout: 1.0  # [s]
  odometry_rate: 200.0      # [Hz] sim time: the estimate on TF odom -> base_link and /odometry
  gait_state_rate: 100.0    # [Hz] sim time
  marker_rate: 10.0         # [Hz] sim time; 0 disables the markers
