<library path="lib/libhexapod_control_nodelet">
  <class name="hexapod_control/TripodControllerNodelet" type="hexapod_control::TripodControllerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Tripod-trot controller of paper Section 5 (gait, Eq. 3, Eq. 12-15, CBC Eq. 16-21, Eq. 22-23) on
      its own state estimate (EKF of IMU and leg kinematics): /low_state (encoders, joint torques, IMU, foot
      switches) -> /joint_command (same tick), TF odom -> base_link and /odometry (the estimate), /gait_state,
      /foothold_request, /diagnostics; /cmd_vel, /foothold_plan, /elevation_map in.</description>
  </class>
</library>
