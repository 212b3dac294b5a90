# Sent by the controller at each lift-off: optimise the footholds of the swinging tripod (Eq. 9).
Header header                          # frame_id: odom; stamp: lift-off time
uint32 step_id                         # increases by one per step; the plan echoes it
uint8 GROUP_A=0                        # legs {0, 2, 4}
uint8 GROUP_B=1                        # legs {1, 3, 5}
uint8 swing_group
uint8[] legs                           # leg indices, in the order of the vectors below (Eq. 6)
geometry_msgs/Point[] preplanned       # p_pre,i from Eq. 3, in odom [m]
float64 max_adjustment                 # Delta h_lim of Eq. 9 per axis [m]; <= 0: the planner's default
float64 deadline                       # [s] after stamp: a plan arriving later is ignored by the controller
