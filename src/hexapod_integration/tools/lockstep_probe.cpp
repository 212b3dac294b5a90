// lockstep_probe: measures the real-time factor of the ROS lockstep loop (bullet_sim +
// TripodControllerNodelet): after the stand-up it commands 0.2 m/s and times `~sim_seconds` of sim time
// against the wall clock, prints `BENCH <~bench_name> rtf=...` and shuts down (required node).
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  ros::init(argc, argv, "lockstep_probe");
  ros::NodeHandle nh, pnh("~");
  const double settle = pnh.param("settle_seconds", 3.0), span = pnh.param("sim_seconds", 10.0);
  const double wall_limit = pnh.param("wall_limit", 120.0);
  const std::string name = pnh.param<std::string>("bench_name", "control.lockstep.nodelets");
  ros::Publisher cmd = nh.advertise<geometry_msgs::Twist>("/cmd_vel", 1);
  double x0 = 0, x1 = 0;
  bool have_odom = false;
  ros::Subscriber odom = nh.subscribe<nav_msgs::Odometry>("/ground_truth/odom", 10, [&](const nav_msgs::Odometry::ConstPtr& o) {
    x1 = o->pose.pose.position.x;
    have_odom = true;
  });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const ros::WallTime start = ros::WallTime::now();
  auto timed_out = [&] { return (ros::WallTime::now() - start).toSec() > wall_limit; };
  while (ros::ok() && (ros::Time::now().toSec() < settle || !have_odom) && !timed_out()) ros::WallDuration(0.01).sleep();
  geometry_msgs::Twist t;
  t.linear.x = 0.2;
  const double s0 = ros::Time::now().toSec();
  const ros::WallTime w0 = ros::WallTime::now();
  x0 = x1;
  while (ros::ok() && ros::Time::now().toSec() < s0 + span && !timed_out()) {
    cmd.publish(t);
    ros::WallDuration(0.02).sleep();
  }
  const double sim = ros::Time::now().toSec() - s0, wall = (ros::WallTime::now() - w0).toSec();
  std::printf("BENCH %s rtf=%.2f sim_s=%.1f wall_s=%.1f distance_m=%.2f\n", name.c_str(), wall > 0 ? sim / wall : 0.0,
              sim, wall, x1 - x0);
  std::fflush(stdout);
  spinner.stop();
  ros::shutdown();
  return timed_out() ? 1 : 0;
}
