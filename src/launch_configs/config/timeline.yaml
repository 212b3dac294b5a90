# The deterministic lockstep mode (walk_experiment.launch clock:=sim, deterministic_walk ~timeline/...):
# latencies in sim time from a camera frame's stamp to its map's first use, and from a foothold request
# (lift-off) to its plan's first use. Defaults: the p95 that make bench measures for the ROS stack on the
# 2-core reference machine (docs/performance.md), rounded up to the next millisecond tick, so the robot
# gets no fresher data than it would from the nodelets.
map_latency: 0.012    # [s] [0, 1]  perception.latency.25k p95 (cloud -> /elevation_map) 9.9-11.2 ms
plan_latency: 0.001   # [s] [0, 1]  planner solve p95 48 us + the in-manager hand-over: one tick
parallel: true        # fuse the cloud on a worker thread while the physics runs (the result is the same)
