#!/usr/bin/env python3
"""Generates urdf/hexapod.urdf, the single source of the robot's geometry, from the parameters below.

Debian ships no xacro, so the URDF is plain XML written by this script and committed; edit the
parameters here and run `scripts/generate_urdf.py > urdf/hexapod.urdf` (a test checks that the
committed file is what this script writes).

Leg numbering (paper Section 2.2; counter-clockwise seen from above, starting at the right front):
    0 rf (right front)   1 rm (right middle)   2 rr (right rear)
    3 lr (left rear)     4 lm (left middle)    5 lf (left front)
so the two tripods are group A = {0, 2, 4} = {rf, rr, lm} and group B = {1, 3, 5} = {rm, lr, lf},
the grouping of the paper's Fig. 17 (back-right, middle-left, front-right in one group).

Per leg: a massless fixed frame <leg>_hip_frame at the hip yaw axis, parallel to base_link (the
paper's LCS), then hip yaw (z), thigh pitch and shank pitch (both about the leg's -y axis, so a
positive angle lifts the segment). With all joints at zero the leg points straight out along its
mounting direction; the knee is up (insect posture) for negative shank angles.
"""
import math
import sys

# ---- parameters (SI units) -------------------------------------------------------------------
BODY_SIZE = (0.50, 0.24, 0.10)          # box [m]: length (x), width (y), height (z)
BODY_MASS = 16.0                        # [kg], includes electronics and battery
# hip positions in base_link [m] and mounting yaw [rad] (direction the leg points at q = 0)
LEGS = [
    # name, x, y, mount yaw
    ("rf", 0.22, -0.10, -math.pi / 4),
    ("rm", 0.00, -0.14, -math.pi / 2),   # middle legs mounted farther out (paper 2.1)
    ("rr", -0.22, -0.10, -3 * math.pi / 4),
    ("lr", -0.22, 0.10, 3 * math.pi / 4),
    ("lm", 0.00, 0.14, math.pi / 2),
    ("lf", 0.22, 0.10, math.pi / 4),
]
COXA_LEN, COXA_MASS, COXA_RADIUS = 0.06, 0.30, 0.035
THIGH_LEN, THIGH_MASS, THIGH_RADIUS = 0.15, 0.60, 0.025
SHANK_LEN, SHANK_MASS, SHANK_RADIUS = 0.25, 0.25, 0.015
FOOT_RADIUS, FOOT_MASS = 0.02, 0.05
# joint limits: (lower, upper) [rad], effort [N m], velocity [rad/s]
HIP_LIMITS = (-0.70, 0.70, 40.0, 8.0)
THIGH_LIMITS = (-1.20, 1.50, 60.0, 8.0)
SHANK_LIMITS = (-2.70, -0.10, 60.0, 8.0)
JOINT_DAMPING, JOINT_FRICTION = 0.1, 0.0
# depth camera on the head: position in base_link [m], pitch down [rad]
CAMERA_XYZ = (0.27, 0.0, 0.06)
CAMERA_PITCH = 0.84                    # 48 deg down: with an 87x58 deg FOV at 0.3 m body height it sees ~0.4-1.4 m ahead
CAMERA_MASS, CAMERA_SIZE = 0.2, (0.03, 0.10, 0.03)


def f(v):
    s = f"{v:.9f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def vec(*v):
    return " ".join(f(x) for x in v)


def box_inertia(m, x, y, z):
    return (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12)


def cyl_x_inertia(m, r, l):
    """Solid cylinder along x."""
    ixx = m * r * r / 2
    iyy = izz = m * (3 * r * r + l * l) / 12
    return (ixx, iyy, izz)


def sphere_inertia(m, r):
    i = 2 * m * r * r / 5
    return (i, i, i)


def inertial(m, com, inertia, ind):
    ixx, iyy, izz = inertia
    p = " " * ind
    return (f'{p}<inertial>\n{p}  <origin xyz="{vec(*com)}" rpy="0 0 0"/>\n{p}  <mass value="{f(m)}"/>\n'
            f'{p}  <inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>\n'
            f'{p}</inertial>\n')


def geom_cyl_x(r, l, color):
    # URDF cylinders are along z: rotate by pi/2 about y to lie along x, centred at l/2
    g = f'<origin xyz="{f(l / 2)} 0 0" rpy="0 {f(math.pi / 2)} 0"/><geometry><cylinder radius="{f(r)}" length="{f(l)}"/></geometry>'
    return (f'    <visual>{g}<material name="{color}"/></visual>\n'
            f'    <collision>{g}</collision>\n')


def joint(name, jtype, parent, child, xyz, rpy, axis=None, limits=None):
    s = f'  <joint name="{name}" type="{jtype}">\n    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
    s += f'    <origin xyz="{vec(*xyz)}" rpy="{vec(*rpy)}"/>\n'
    if axis:
        s += f'    <axis xyz="{vec(*axis)}"/>\n'
    if limits:
        lo, hi, eff, vel = limits
        s += f'    <limit lower="{f(lo)}" upper="{f(hi)}" effort="{f(eff)}" velocity="{f(vel)}"/>\n'
        s += f'    <dynamics damping="{f(JOINT_DAMPING)}" friction="{f(JOINT_FRICTION)}"/>\n'
    return s + "  </joint>\n"


def leg(name, x, y, yaw):
    s = f"  <!-- leg {name} -->\n"
    s += f'  <link name="{name}_hip_frame"/>\n'
    s += joint(f"{name}_hip_frame_joint", "fixed", "base_link", f"{name}_hip_frame", (x, y, 0), (0, 0, 0))
    s += f'  <link name="{name}_coxa">\n' + inertial(COXA_MASS, (COXA_LEN / 2, 0, 0), cyl_x_inertia(COXA_MASS, COXA_RADIUS, COXA_LEN), 4)
    s += geom_cyl_x(COXA_RADIUS, COXA_LEN, "grey") + "  </link>\n"
    s += joint(f"{name}_hip_joint", "revolute", f"{name}_hip_frame", f"{name}_coxa", (0, 0, 0), (0, 0, yaw), (0, 0, 1), HIP_LIMITS)
    s += f'  <link name="{name}_thigh">\n' + inertial(THIGH_MASS, (THIGH_LEN / 2, 0, 0), cyl_x_inertia(THIGH_MASS, THIGH_RADIUS, THIGH_LEN), 4)
    s += geom_cyl_x(THIGH_RADIUS, THIGH_LEN, "orange") + "  </link>\n"
    s += joint(f"{name}_thigh_joint", "revolute", f"{name}_coxa", f"{name}_thigh", (COXA_LEN, 0, 0), (0, 0, 0), (0, -1, 0), THIGH_LIMITS)
    s += f'  <link name="{name}_shank">\n' + inertial(SHANK_MASS, (SHANK_LEN / 2, 0, 0), cyl_x_inertia(SHANK_MASS, SHANK_RADIUS, SHANK_LEN), 4)
    s += geom_cyl_x(SHANK_RADIUS, SHANK_LEN - FOOT_RADIUS, "grey") + "  </link>\n"
    s += joint(f"{name}_shank_joint", "revolute", f"{name}_thigh", f"{name}_shank", (THIGH_LEN, 0, 0), (0, 0, 0), (0, -1, 0), SHANK_LIMITS)
    sphere = f'<origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="{f(FOOT_RADIUS)}"/></geometry>'
    s += (f'  <link name="{name}_foot">\n' + inertial(FOOT_MASS, (0, 0, 0), sphere_inertia(FOOT_MASS, FOOT_RADIUS), 4)
          + f'    <visual>{sphere}<material name="black"/></visual>\n    <collision>{sphere}</collision>\n  </link>\n')
    s += joint(f"{name}_foot_joint", "fixed", f"{name}_shank", f"{name}_foot", (SHANK_LEN, 0, 0), (0, 0, 0))
    return s


def main():
    bx, by, bz = BODY_SIZE
    out = ['<?xml version="1.0"?>\n',
           "<!-- GENERATED by hexapod_description/scripts/generate_urdf.py: edit the script, not this file. -->\n",
           '<robot name="hexapod">\n',
           '  <material name="grey"><color rgba="0.55 0.57 0.6 1"/></material>\n',
           '  <material name="orange"><color rgba="0.95 0.5 0.1 1"/></material>\n',
           '  <material name="black"><color rgba="0.1 0.1 0.1 1"/></material>\n',
           '  <material name="blue"><color rgba="0.2 0.3 0.7 1"/></material>\n']
    g = f'<origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="{vec(bx, by, bz)}"/></geometry>'
    # KDL (robot_state_publisher) cannot give the root link an inertia: base_link carries the body's geometry,
    # the fixed child base_inertia its mass. Loader and simulator merge fixed children into the base body.
    out.append('  <link name="base_link">\n'
               + f'    <visual>{g}<material name="blue"/></visual>\n    <collision>{g}</collision>\n  </link>\n')
    out.append('  <link name="base_inertia">\n' + inertial(BODY_MASS, (0, 0, 0), box_inertia(BODY_MASS, bx, by, bz), 4)
               + '  </link>\n')
    out.append(joint("base_inertia_joint", "fixed", "base_link", "base_inertia", (0, 0, 0), (0, 0, 0)))
    for name, x, y, yaw in LEGS:
        out.append(leg(name, x, y, yaw))
    cx, cy, cz = CAMERA_SIZE
    g = f'<origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="{vec(cx, cy, cz)}"/></geometry>'
    out.append("  <!-- depth camera on the head: camera_link is REP-103 (x forward), the optical frame z forward -->\n")
    out.append('  <link name="camera_link">\n' + inertial(CAMERA_MASS, (0, 0, 0), box_inertia(CAMERA_MASS, cx, cy, cz), 4)
               + f'    <visual>{g}<material name="black"/></visual>\n    <collision>{g}</collision>\n  </link>\n')
    out.append(joint("camera_joint", "fixed", "base_link", "camera_link", CAMERA_XYZ, (0, CAMERA_PITCH, 0)))
    out.append('  <link name="camera_depth_optical_frame"/>\n')
    out.append(joint("camera_depth_optical_joint", "fixed", "camera_link", "camera_depth_optical_frame",
                     (0, 0, 0), (-math.pi / 2, 0, -math.pi / 2)))
    out.append("</robot>\n")
    sys.stdout.write("".join(out))


if __name__ == "__main__":
    main()
