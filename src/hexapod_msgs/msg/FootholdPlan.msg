# The planner's answer to one FootholdRequest (Eq. 9-11).
Header header                          # frame_id: odom; stamp: the request's stamp
uint32 step_id                         # the request's step_id
uint8 swing_group
uint8[] legs                           # leg indices, the request's order
geometry_msgs/Point[] footholds        # optimised p*_i in odom [m]; z from the elevation map (or preplanned z)
geometry_msgs/Point[] preplanned       # the request's p_pre,i, echoed
float64 cost_before                    # objective at h_pre
float64 cost_after                     # objective at h*
uint8 STATUS_OK=0                      # converged (or start already optimal)
uint8 STATUS_MAX_ITERATIONS=1          # stopped at the iteration or time limit; the best point found is used
uint8 STATUS_NO_MAP=2                  # no elevation map: footholds = preplanned
uint8 STATUS_SOLVER_FAILED=3           # solver error or non-finite values: footholds = preplanned
uint8 STATUS_OUT_OF_MAP=4              # a preplanned foothold lies outside the map: footholds = preplanned
uint8 status
string status_text
string solver                          # e.g. "lbfgs", "lm", "grid"
uint32 iterations
float64 solve_time                     # [s] wall time of the optimisation
