/// @file nodelet_init.h
/// @brief The nodelet loader swallows an exception thrown in onInit() and reports only "Failed to load
///        nodelet"; every nodelet of the stack initialises through this, so the cause (a ParameterError
///        naming the parameter, value and range; a missing file) is logged at ERROR first.
#pragma once

#include <ros/console.h>

#include <exception>
#include <functional>
#include <string>

namespace hexapod_description {

/// Runs `init`; if it throws, logs "<nodelet>: <what>" at ERROR, runs `on_error` (e.g. ros::requestShutdown
/// for a required nodelet) and rethrows.
inline void initNodelet(const std::string& nodelet, const std::function<void()>& init,
                        const std::function<void()>& on_error = {}) {
  try {
    init();
  } catch (const std::exception& e) {
    ROS_ERROR("%s: %s", nodelet.c_str(), e.what());
    if (on_error) on_error();
    throw;
  }
}

}  // namespace hexapod_description
