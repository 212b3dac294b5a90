# The controller's state, one message per tick (or throttled), for rviz, logs and tests.
Header header                          # frame_id: odom
uint8 MODE_IDLE=0                      # waiting for sensor data
uint8 MODE_STANDING_UP=1
uint8 MODE_STANDING=2
uint8 MODE_WALKING=3
uint8 MODE_DAMPING=4                   # safe stop after stale inputs or a fault
uint8 mode
uint32 step_id                         # current step (one step = one swing of one tripod)
uint8 SWING_NONE=255
uint8 swing_group                      # 0 = A {0,2,4}, 1 = B {1,3,5}, SWING_NONE when all six stand
float64 phase                          # swing phase of the swinging group in [0, 1]
bool[] contact                         # per leg: the foot touches the ground
bool[] swing                           # per leg: scheduled to swing
geometry_msgs/Point[] foot_position    # per leg: measured foot centre in odom [m]
geometry_msgs/Point[] foot_target      # per leg: touchdown target in odom [m] (stance: the support point)
geometry_msgs/Vector3[] force          # per leg: CBC ground reaction force in odom [N]
geometry_msgs/Pose body_target         # desired body pose (Eq. 12-corrected), odom
geometry_msgs/Twist body_velocity_target
uint32 qp_failures                     # cumulative CBC solves that fell back
uint32 planned_steps                   # cumulative steps that used a plan
uint32 blind_steps                     # cumulative steps that used the preplanned footholds
