#!/usr/bin/env python3
"""Publishes /joint_states holding every leg in the nominal stance, so robot_state_publisher and rviz can
show the model without a simulator (Debian ships no joint_state_publisher).

The stance is solved from the URDF itself (planar two-link IK, knee up): each foot `~foot_radius_from_hip`
from its hip yaw axis along the mounting direction and `~foot_depth` below the hip.
"""
import math
import xml.etree.ElementTree as ET

import rospy
import yaml
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import JointState
from tf2_msgs.msg import TFMessage


def stance_angles(urdf_xml, legs, suffixes, reach, depth):
    joints = {j.get("name"): j for j in ET.fromstring(urdf_xml).iter("joint")}

    def x_of(name):
        return float(joints[name].find("origin").get("xyz").split()[0])

    names, positions = [], []
    for leg in legs:
        hip, thigh, shank = (f"{leg}_{s}" for s in suffixes)
        coxa_len, thigh_len, shank_len = x_of(thigh), x_of(shank), x_of(f"{leg}_foot_joint")
        r, z = reach - coxa_len, -depth
        c = (r * r + z * z - thigh_len ** 2 - shank_len ** 2) / (2 * thigh_len * shank_len)
        if abs(c) > 1:
            raise ValueError(f"stance out of reach for leg {leg}: reach {reach} m, depth {depth} m")
        q3 = -math.acos(c)  # knee up
        q2 = math.atan2(z, r) - math.atan2(shank_len * math.sin(q3), thigh_len + shank_len * math.cos(q3))
        names += [hip, thigh, shank]
        positions += [0.0, q2, q3]
    return names, positions


def main():
    rospy.init_node("stance_joint_state_publisher")
    urdf_xml = rospy.get_param("robot_description")
    with open(rospy.get_param("~robot_yaml")) as f:
        semantics = yaml.safe_load(f)
    reach = rospy.get_param("~foot_radius_from_hip", 0.24)
    depth = rospy.get_param("~foot_depth", 0.23)
    names, positions = stance_angles(urdf_xml, semantics["legs"], semantics["joint_suffixes"], reach, depth)
    pub = rospy.Publisher("joint_states", JointState, queue_size=1)
    body_height = rospy.get_param("~odom_body_height", -1.0)
    if body_height >= 0:
        # Debian ships no static_transform_publisher: put base_link above odom ourselves.
        tf_pub = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
        t = TransformStamped()
        t.header.stamp = rospy.Time.now()
        t.header.frame_id, t.child_frame_id = "odom", "base_link"
        t.transform.translation.z = body_height
        t.transform.rotation.w = 1.0
        tf_pub.publish(TFMessage([t]))
    rate = rospy.Rate(rospy.get_param("~rate", 10.0))
    msg = JointState(name=names, position=positions, velocity=[0.0] * len(names), effort=[0.0] * len(names))
    while not rospy.is_shutdown():
        msg.header.stamp = rospy.Time.now()
        pub.publish(msg)
        rate.sleep()


if __name__ == "__main__":
    main()
