// Small helpers for the perception nodelets' diagnostic_msgs output.
#pragma once

#include <diagnostic_msgs/KeyValue.h>

#include <sstream>
#include <string>

namespace hexapod_perception {
namespace ros_layer {

/// A diagnostic key/value pair with the value printed as a number.
inline diagnostic_msgs::KeyValue keyValue(const std::string& key, double value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  std::ostringstream os;
  os << value;
  kv.value = os.str();
  return kv;
}

}  // namespace ros_layer
}  // namespace hexapod_perception
