# hexapod_planner/FootholdPlannerNodelet parameters (private namespace). Validated at start-up
# (include/hexapod_planner/ros/params.h); docs/planner.md explains each choice.

# NDCI costmap (Eq. 1-2)
sigma_cells: 2.0          # smoothing factor sigma = kernel half-extent, in cells [1, 10] (both axes;
                          # sigma_x_cells / sigma_y_cells override per axis). 1 cell leaves zero-gradient
                          # terraces at cell centres; 2-3 cells worked in closed loop.
unknown_cost: 0.12        # [m] edge value given to unknown (NaN) cells and to the outside of the map [0, 10]

# Foothold optimisation (Eq. 9-11)
alpha: 1.0                # weight of sum_i J(h_i) [-] (0, 1e3]
beta: 5.0                 # weight of D: stay near the preplanned footholds [1/m] (0, 1e4]
gamma: 2.0                # weight of Q: adjust the group in the same direction [1/m] [0, 1e4]
max_adjustment: 0.06      # Delta h_lim per axis [m] (0, 0.5]; a request's max_adjustment > 0 overrides it
solver: lbfgs             # lbfgs (default: NLopt LBFGS + lattice seed) | lm (bounded Levenberg-Marquardt + lattice seed)
seed_step: 0.04           # lattice seed for the continuous solvers [m]: < 0 map resolution, 0 off
seed_candidates: 3        # polish from the k best lattice sums [1, 50]; 1 = only if the lattice beats the local optimum
seed_separation: 1.5      # skip candidates within this many lattice steps of the local optimum [0, 10]
seed_margin: 1.0          # [m] skip candidates whose lattice value exceeds the best so far by this [0, 10]
max_iterations: 200       # objective evaluations (NLopt) or iterations (LM) [1, 100000]
max_time: 0.005           # [s] per solve (0, 10]; on the limit the best point found is used
x_tolerance: 1.0e-5      # [m] step tolerance of the solvers (0, 1e-2]
f_tolerance: 1.0e-10     # [m] objective-change tolerance [0, 1e-2]

# ROS layer
map_timeout: 1.0          # [s] a map older than this (request stamp - map stamp) -> STATUS_NO_MAP (0, 3600]
costmap_scale: 0.12       # [m] J shown as occupancy 100 on /planner/costmap (0, 10]
edge_marker_threshold: 0.02  # [m] optimised footholds with J above this are drawn red [0, 10]
