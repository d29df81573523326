// board_link: the host side of the MBot control board's serial link (board_protocol.hpp), so
// that the stack runs on an MBot with its stock firmware and no other MBot software.
//   device     [board] port (default /dev/mbot_lcm; the simulator's --board-port
//              pseudo-terminal), reopened every reopen_s while missing or after an error
//   mode       velocity: MBOT_MOTOR_COMMAND goes to the board as twist2D_t (its loops);
//              pwm: our firmware core runs here on a timer at its control period (each step
//              on the newest encoder reading) and sends duty
//   clock      the host's wall clock, sent to the board as timesyncs (timesync_hz) and
//              published on MBOT_TIMESYNC; with --bus-clock (the simulator) or --lockstep
//              the bus's MBOT_TIMESYNC instead
//   subscribes MBOT_MOTOR_COMMAND, RESET_ODOMETRY (MBOT_TIMESYNC with --bus-clock/--lockstep),
//              LIDAR (silent for lidar_timeout_s once heard: the robot is held still)
//   publishes  MBOT_ENCODERS, MBOT_IMU, ODOMETRY (and in pwm mode MBOT_WHEEL_PWM,
//              MBOT_WHEEL_SPEEDS, MBOT_FIRMWARE_STATUS), MBOT_TIMESYNC (its own clock)
//   lockstep   one step per MBOT_TIMESYNC tick: that tick's frames are waited for and stamped
//              with the tick, commands go out at the next tick, one timesync per tick
//   settings   [board] (config/board/*.toml) and, for pwm mode, [firmware]
#include <spdlog/spdlog.h>

#include "board/board_lcm.hpp"
#include "board/board_loop_lcm.hpp"
#include "common/process_lcm.hpp"
#include "common/realtime.hpp"
#include "mbot_firmware/calibration.hpp"
#include "mbot_firmware/firmware_settings.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  using namespace mbot::board;
  LinkOptions o;
  fw::FirmwareConfig fwc;
  bool bus_clock = false;
  std::string timing_json;
  int rt_priority = 0;
  std::string after, commander;
  auto options = [&](CLI::App& app, settings::Settings& s) {
    s.bind("board", link_fields(o));
    s.bind("firmware", fw::firmware_fields(fwc));
    app.add_flag("--bus-clock", bus_clock,
                 "take the time from MBOT_TIMESYNC on the bus (the simulator's)");
    app.add_option("--timing-json", timing_json, "write the pwm loop's timing here at exit");
    app.add_option("--rt-priority", rt_priority,
                   "run at this SCHED_FIFO priority (1-99; 0: normal scheduling), as a wheel "
                   "loop on the host should")
        ->check(CLI::Range(0, 99));
    app.add_option("--lockstep-after", after,
                   "in lockstep, each tick waits for this emulated device's driver (lidar: "
                   "rplidar_driver's SIM_DEVICE_BYTES), so that its messages come first");
    app.add_option("--lockstep-commander", commander,
                   "in lockstep, a tick's commands go to the board once this participant (the "
                   "controller) has acknowledged it: within the tick, as to mbot_firmware");
  };
  return run_process(
      argc, argv, {"board_link", "MBot board link (stock firmware protocol)"}, options,
      [&](const ProcessFlags& pf) {
        const ChannelNames name(
            pf.channel_overrides,
            {"MBOT_ENCODERS", "MBOT_FIRMWARE_STATUS", "MBOT_IMU", "LIDAR", "MBOT_MOTOR_COMMAND",
             "MBOT_TIMESYNC", "MBOT_WHEEL_PWM", "MBOT_WHEEL_SPEEDS", "ODOMETRY", "RESET_ODOMETRY",
             "SIM_ACK", "SIM_DEVICE_BYTES"});
        if (o.left_sign == 0 || o.right_sign == 0)
          throw std::invalid_argument("[board] left_sign and right_sign are 1 or -1");
        const bool pwm = o.mode == "pwm";
        if (pwm) fwc.calibration = fw::default_calibration();
        if (const auto why = set_realtime_priority(rt_priority); !why.empty())
          spdlog::warn("board_link: {}", why);
        else if (rt_priority > 0)
          spdlog::info("board_link: SCHED_FIFO priority {}", rt_priority);
        Bus bus(pf.url);
        const auto& stop_requested = install_stop_signals();
        BoardLink link(o);
        BoardBridge bridge(bus, name, link, fwc, pwm);
        LinkLoop loop(bus, name, link, bridge, pf.lockstep, bus_clock || !pf.lockstep.empty(),
                      after, commander);
        spdlog::info("board_link: {} in {} mode{}", o.port, o.mode,
                     pf.lockstep.empty() ? "" : ", lockstep");
        loop.run(stop_requested);
        loop.finish(timing_json);
        return 0;
      });
}
