// mbot_inject: publishes bad input for robustness tests: garbage bytes, a message of the wrong
// type, a truncated message, and non-finite values, on the given channels.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/mbot_motor_command_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/robot_path_t.hpp>
#include <random>
#include <thread>
#include <vector>

int main(int argc, char** argv) {
  CLI::App app{"publish bad input on LCM channels"};
  std::vector<std::string> channels;
  int repeat = 20;
  std::string url;
  app.add_option("channels", channels, "channels to flood")->required();
  app.add_option("--repeat", repeat, "messages of each kind per channel");
  app.add_option("--lcm-url", url, "LCM provider URL");
  CLI11_PARSE(app, argc, argv);
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::cerr << "mbot_inject: cannot open LCM\n";
    return 2;
  }
  std::mt19937 rng(7);
  int sent = 0;
  for (int r = 0; r < repeat; ++r) {
    for (const auto& ch : channels) {
      std::vector<uint8_t> junk(1 + rng() % 300);
      for (auto& b : junk) b = static_cast<uint8_t>(rng());
      lcm.publish(ch, junk.data(), static_cast<unsigned>(junk.size()));
      mbot_lcm_msgs::lidar_t wrong{};  // wrong type for every channel we flood
      wrong.num_ranges = 2;
      wrong.ranges = {NAN, -1.0f};
      wrong.thetas = {0.0f, INFINITY};
      wrong.times = {0, 0};
      wrong.intensities = {0, 0};
      lcm.publish(ch, &wrong);
      std::vector<uint8_t> buf(wrong.getEncodedSize());
      wrong.encode(buf.data(), 0, static_cast<int>(buf.size()));
      lcm.publish(ch, buf.data(), static_cast<unsigned>(buf.size() / 2));  // truncated
      sent += 3;
    }
    mbot_lcm_msgs::mbot_motor_command_t nan_cmd{};
    nan_cmd.trans_v = NAN;
    nan_cmd.angular_v = INFINITY;
    lcm.publish("MBOT_MOTOR_COMMAND", &nan_cmd);
    mbot_lcm_msgs::robot_path_t nan_path{};
    nan_path.path_length = 1;
    nan_path.path.resize(1);
    nan_path.path[0].x = NAN;
    lcm.publish("CONTROLLER_PATH_BAD", &nan_path);
    sent += 2;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::cout << "mbot_inject: sent " << sent << " bad messages\n";
  return 0;
}
