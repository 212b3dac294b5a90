<library path="lib/libhexapod_sim_nodelet">
  <class name="hexapod_sim/BulletSimNodelet" type="hexapod_sim::BulletSimNodelet" base_class_type="nodelet::Nodelet">
    <description>Bullet simulation of the hexapod (URDF -> btMultiBody, terrain files, Embree depth camera):
      /joint_command in; /low_state, /joint_states, /foot_contacts, /imu/data, /ground_truth/odom, TF odom -> base_link,
      /camera/depth/points and /clock out; lockstep or free-running; services ~reset_robot, ~load_terrain.</description>
  </class>
</library>
