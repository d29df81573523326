// fault_injector: relays the stack's messages with faults, one kind per run (./mbot eval faults;
// config/launch/faults.toml). The publishers run with --channel NAME=NAME_RAW; the injector
// republishes each on NAME: lost, delayed, duplicated, overtaken, with corrupted bytes or stamped
// off by a clock offset, as --fault says. Nothing in the other processes changes for it.
//   subscribes NAME_RAW for every --relay NAME, SIM_ACK (lockstep)
//   publishes  NAME, SIM_ACK (its own, and for the receivers of a trigger it withheld)
//   lockstep   --lockstep NAME: a participant; it acknowledges a tick when everything it
//              delivered in the tick has been handled (faults/fault_injector.hpp)
//   --report F the counts per channel (JSON) at exit
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>

#include "common/process_lcm.hpp"
#include "faults/relay_lcm.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  faults::RelayOptions o;
  auto options = [&](CLI::App& app, settings::Settings&) {
    app.add_option("--fault", o.fault,
                   "none | drop:CHANNELS:P | delay:CHANNELS:MEAN_S:JITTER_S | duplicate:CHANNELS:P "
                   "| reorder:CHANNELS:P | corrupt:CHANNELS:P | offset:CHANNELS:S (CHANNELS: all "
                   "or A,B)")
        ->capture_default_str();
    app.add_option("--relay", o.relay, "channels to relay from NAME_RAW (comma-separated)")
        ->delimiter(',')
        ->required();
    app.add_option("--protect", o.protect, "relayed channels never faulted (comma-separated)")
        ->delimiter(',');
    app.add_option("--raw-suffix", o.raw_suffix, "suffix of the channels relayed from")
        ->capture_default_str();
    app.add_option("--clock", o.clock, "the relayed channel that carries the time")
        ->capture_default_str();
    app.add_option("--participants", o.participants,
                   "the simulator's other lockstep participants (comma-separated)")
        ->delimiter(',');
    app.add_option("--trigger", o.triggers,
                   "CHANNEL=NAME[,NAME]: the participants that acknowledge each message of a "
                   "relayed channel (repeatable)");
    app.add_option("--seed", o.seed, "random seed")->capture_default_str();
    app.add_option("--start-after", o.start_after_s, "s of simulated time without faults first")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    app.add_option("--ack-timeout", o.ack_timeout_s,
                   "s of wall time to wait for the acknowledgement of a message delivered out of "
                   "turn")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--report", o.report, "write the counts per channel (JSON) here at exit");
  };
  return run_process(
      argc, argv,
      {"faults", "fault injector: relays the stack's messages with faults",
       "participant name for SIM_ACK"},
      options, [&](const ProcessFlags& pf) {
        if (!pf.channel_overrides.empty())
          throw std::invalid_argument("fault_injector takes no --channel (it relays --relay)");
        Bus bus(pf.url);
        const auto& stop_requested = install_stop_signals();
        faults::Relay relay(bus, o, pf.lockstep);
        const auto t0 = std::chrono::steady_clock::now();
        while (!stop_requested) {
          if (!bus.handle(50) && !stop_requested) throw std::runtime_error("LCM bus error");
          relay.poll(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        spdlog::info("faults: stopped: {}", relay.summary());
        if (!o.report.empty()) relay.write_report(o.report);
        return 0;
      });
}
