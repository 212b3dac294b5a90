<library path="lib/libhexapod_control_nodelet">
  <class name="hexapod_control/TripodControllerNodelet" type="hexapod_control::TripodControllerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Tripod-trot controller of paper Section 5 (gait, Eq. 3, Eq. 12-15, CBC Eq. 16-21, Eq. 22-23),
      lockstep with the simulator: /joint_states + /foot_contacts (+ /imu/data, /ground_truth/odom) -> /joint_command
      (tick = /foot_contacts.tick), /gait_state, /foothold_request; /cmd_vel, /foothold_plan, /elevation_map in.</description>
  </class>
</library>
