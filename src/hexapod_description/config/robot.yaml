# Robot semantics that the URDF cannot say. Geometry, masses, limits: read them from urdf/hexapod.urdf.
# Leg index = position in `legs` (paper numbering, counter-clockwise from the right front).
base_link: base_link
legs: [rf, rm, rr, lr, lm, lf]
# Joint names are <leg>_<suffix>, in the leg's serial order (hip yaw, thigh pitch, shank pitch).
joint_suffixes: [hip_joint, thigh_joint, shank_joint]
hip_frame_suffix: _hip_frame        # the leg coordinate system (LCS): at the hip, parallel to base_link
foot_link_suffix: _foot             # sphere foot; its origin is the foot centre
# Tripod groups (paper Eq. 6): group A swings while group B stands, and vice versa.
tripod_groups:
  A: [0, 2, 4]                      # rf, rr, lm
  B: [1, 3, 5]                      # rm, lr, lf
camera_optical_frame: camera_depth_optical_frame
