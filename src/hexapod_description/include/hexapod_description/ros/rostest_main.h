/// @file rostest_main.h
/// @brief The `main()` of every rostest of the stack (header-only; ros_control's controller_manager tests
///        are the pattern): InitGoogleTest, ros::init, an AsyncSpinner, RUN_ALL_TESTS, shutdown.
#pragma once

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <functional>
#include <memory>

namespace hexapod_description {

/// Runs the gtests of a rostest as ROS node `node` with an AsyncSpinner of `spinner_threads` threads.
/// `setup`, if given, runs after ros::init and before the tests (subscriptions, fixtures shared by every
/// test); whatever it returns is kept alive until the tests end.
inline int runRostest(int argc, char** argv, const char* node, int spinner_threads = 1,
                      const std::function<std::shared_ptr<void>()>& setup = {}) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, node);
  ros::NodeHandle nh;  // keeps the node up between tests
  std::shared_ptr<void> keep = setup ? setup() : nullptr;
  ros::AsyncSpinner spinner(spinner_threads);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  keep.reset();
  ros::shutdown();
  return rc;
}

}  // namespace hexapod_description
