// Placeholder replaced below.
#include "tools/odometry_eval.hpp"
#include <stdexcept>
namespace mbot::tools {
int run_odometry_eval(const std::string&, const std::string&, const std::string&) {
  throw std::runtime_error("odometry eval not built yet");
}
}  // namespace mbot::tools
