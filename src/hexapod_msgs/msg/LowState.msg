# Everything the robot's low-level sensors report for one control tick, in one message, so that a 1 kHz
# controller wakes once per tick instead of once per sensor topic (the pattern of unitree_legged_msgs/LowState).
# Only what a real hexapod measures: encoders, measured joint torques, the IMU and the foot switches. No pose,
# no contact forces or points (ground truth is on /ground_truth/*).
# bullet_sim publishes it on /low_state at every tick, next to the standard /joint_states and /imu/data that
# rviz, robot_state_publisher and rostopic read at their own rates.
Header header                  # stamp: sample time
uint64 tick                    # tick counter; the JointCommand answering this state carries the same tick
uint32 epoch                   # incremented when the simulator teleports the robot (reset, new terrain); a
                               # real driver keeps 0. A change restarts the estimator and the controller.
sensor_msgs/JointState joints  # every joint, the driver's joint order: position (encoder) [rad], velocity
                               # (the driver's finite difference) [rad/s], effort (measured torque) [N m]
sensor_msgs/Imu imu            # imu.header.frame_id: the IMU's frame (base_link); orientation_covariance[0]
                               # = -1 when the IMU gives no orientation (REP-145)
bool[] foot_switch             # per leg (robot.yaml leg order): the foot switch is pressed; empty when the
                               # robot has none (the controller then estimates contact from the joint torques)
