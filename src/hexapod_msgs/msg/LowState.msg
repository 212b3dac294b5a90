# Everything the robot's low-level sensors report for one control tick, in one message, so that a 1 kHz
# controller wakes once per tick instead of once per sensor topic (the pattern of unitree_legged_msgs/LowState).
# bullet_sim publishes it on /low_state at every tick, next to the standard /joint_states, /imu/data and
# /foot_contacts that rviz, robot_state_publisher and rostopic read at their own rates.
Header header                  # stamp: sample time; frame_id: the frame of the contact points (odom)
uint64 tick                    # tick counter; the JointCommand answering this state carries the same tick
sensor_msgs/JointState joints  # every joint, the simulator's joint order
sensor_msgs/Imu imu            # imu.header.frame_id: the IMU's frame (base_link)
FootContact[] contacts         # leg order (config/robot.yaml)
