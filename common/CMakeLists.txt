mbot_component(common DEPS Eigen3::Eigen mbot_opencv nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog
               tomlplusplus::tomlplusplus CLI11::CLI11 ZLIB::ZLIB
               LCM_DEPS Threads::Threads)
