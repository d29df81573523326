mbot_component(slam DEPS common Eigen3::Eigen Ceres::ceres LCM_DEPS common_lcm firmware_tools CLI11::CLI11)
