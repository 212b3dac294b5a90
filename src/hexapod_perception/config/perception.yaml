# hexapod_perception parameters (loaded into the ElevationMappingNodelet's private namespace by
# launch/perception.launch; read and validated in include/hexapod_perception/ros/params.h).
map_frame: odom
robot_frame: base_link
cloud_topic: /camera/depth/points
cloud_queue_size: 10                   # tf2 MessageFilter queue [clouds] = 0.33 s of TF latency at 30 Hz
tf_wait_warn: 0.2                      # [s]
idle_publish_rate: 2.0                 # [Hz] re-publish when the camera is silent
stale_timeout: 0.5                     # [s] no cloud for this long = camera stale (diagnostics WARN)
points_rate: 5.0                       # [Hz] /elevation_map/points and /elevation_map/edges
markers_rate: 1.0                      # [Hz] /octomap/occupied
diagnostics_rate: 1.0                  # [Hz]

cloud_filter:
  min_depth: 0.1        # [m] along the optical axis
  max_depth: 3.0        # [m]
  voxel_size: 0.0       # [m] PCL VoxelGrid; 0 = off (the carve merges points per voxel, cheaper: docs/perception.md)

self_filter:            # remove the robot's own legs from the clouds (the head camera sees the front legs)
  enabled: true
  # capsules along each leg's thigh -> shank -> foot link origins (legs and links from
  # hexapod_description's robot.yaml + URDF; ~urdf_path or /robot_description; TF from robot_state_publisher)
  radius: 0.04          # [m] shank 0.015, thigh 0.025, foot 0.02 + margin
  wait: 2.0             # [s] clouds are held (not fused) until the legs' TF exists, at most this long

terrain_map:
  resolution: 0.02      # [m] voxel = grid cell (paper: 2 cm)
  prob_hit: 0.7
  prob_miss: 0.4
  clamp_min: 0.12
  clamp_max: 0.97
  occupancy_threshold: 0.5
  carve_free_space: true
  merge_stop_voxels: 8         # stop a ray after 8 voxels already carved by others (98 % of the voxels, 44 % of the steps)
  carve_interleave: 2          # rays of every 2nd hit voxel per cloud, alternating (1 = all; bench: docs/perception.md)
  free_cache: true             # skip misses on voxels known clamped free, hits on voxels clamped occupied (exact, 2 x 1 MB bit sets)
  max_range: 4.0        # [m]
  keep_half_size: 1.5   # [m] map kept in x-y around base_link
  band_min: -0.5        # [m] relative to base_link
  band_max: 0.2         # [m]
  crop_distance: 0.25   # [m]
  crop_every: 90        # [clouds]
  deferred_crop: true   # crop + prune after /elevation_map is published, not inside the insertion
  prune_on_crop: true
  height_gain: 0.3

elevation_grid:
  rows: 100             # along x (paper: 100 x 50)
  cols: 50              # along y
  resolution: 0.02      # [m]
  offset_ahead: 0.3     # [m] window centre ahead of base_link
  band_min: -0.5        # [m] relative to base_link
  band_max: 0.2         # [m]

edge_detector:
  radius: 1             # 3 x 3 morphological gradient
