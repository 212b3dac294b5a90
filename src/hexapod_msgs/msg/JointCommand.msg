# One actuator command per joint for one control tick (paper Eq. 23). The actuator model (simulator or
# motor driver) applies, at its own rate until the next command arrives,
#   tau = effort + kp * (position - q) + kd * (velocity - qd)
# clamped to the joint's URDF effort limit.
Header header        # stamp: the control tick this command belongs to (sim time)
uint64 tick          # the tick counter of the joint state it answers (lockstep: the simulator waits for it)
string[] name        # joint names; every array below has this length
float64[] position   # q*  [rad]
float64[] velocity   # qd* [rad/s]
float64[] effort     # feed-forward torque J^T f [N m]
float64[] kp         # joint stiffness [N m/rad]
float64[] kd         # joint damping [N m s/rad]
