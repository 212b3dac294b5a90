// bullet_sim: hexapod_sim/BulletSimNodelet as a plain node (`rosrun hexapod_sim bullet_sim`), the way
// image_proc wraps its nodelets. Launch files load the nodelet (launch/sim.launch).
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "bullet_sim");
  nodelet::Loader loader(false);  // no load/unload services: this process is the simulator only
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string nodelet_argv;
  if (!loader.load(ros::this_node::getName(), "hexapod_sim/BulletSimNodelet", remappings, nodelet_argv)) {
    ROS_FATAL("bullet_sim: could not load hexapod_sim/BulletSimNodelet");
    return 1;
  }
  ros::spin();
  return 0;
}
