// hand_valve_sim: the simulated valve terminal on a UDP port, for graphs run on the wall clock
// without the hand (README.md, "Simulated terminal").
//   hand_valve_sim [--address A] [--port P] [--supply PA] [--seed N] [--duration S]
//                  [--setpoint-log FILE]
// --setpoint-log writes a line per SETPOINT taken, for the latency benchmark
// (bench/hand_latency.sh): the CLOCK_MONOTONIC ns just after its receive returned, its seq, its
// mode (0 SAFE, 1 PRESSURE) and its twelve absolute pressures in Pa.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <thread>

#include "hand/valve_terminal/simulated_valve_terminal.h"

namespace {

volatile std::sig_atomic_t stop = 0;

int Usage(const char* why) {
  std::fprintf(stderr,
               "hand_valve_sim: %s\nusage: hand_valve_sim [--address A (127.0.0.1)] [--port P "
               "(7777)] [--supply PA gauge (400000)] [--seed N (1)] [--duration S (forever)] "
               "[--setpoint-log FILE]\n",
               why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using plexus::hand::valve::SimulatedValveTerminal;
  SimulatedValveTerminal::Settings settings;
  settings.port = 7777;
  double duration = -1.0;
  std::FILE* log = nullptr;
  for (int i = 1; i < argc; ++i) {
    const std::string_view flag = argv[i];
    if (i + 1 >= argc) return Usage(("no value after " + std::string(flag)).c_str());
    const char* value = argv[++i];
    char* end = nullptr;
    if (flag == "--address") {
      settings.address = value;
      continue;
    }
    if (flag == "--setpoint-log") {
      log = std::fopen(value, "w");
      if (log == nullptr) return Usage(("cannot write " + std::string(value)).c_str());
      std::fprintf(log, "# received_ns seq mode p0 ... p11 (absolute Pa)\n");
      settings.on_setpoint = [log](std::int64_t received_ns, std::uint32_t seq,
                                   const plexus::hand::valve::Setpoint& setpoint) {
        std::fprintf(log, "%lld %u %d", static_cast<long long>(received_ns), seq,
                     static_cast<int>(setpoint.mode));
        for (const float pressure : setpoint.pressure_pa) std::fprintf(log, " %.1f", pressure);
        std::fputc('\n', log);
      };
      continue;
    }
    const double number = std::strtod(value, &end);
    if (end == value || *end != '\0') return Usage(("not a number: " + std::string(value)).c_str());
    if (flag == "--port" && number >= 0 && number <= 65535) {
      settings.port = static_cast<std::uint16_t>(number);
    } else if (flag == "--supply" && number > 0) {
      settings.model.supply_gauge_pa = number;
    } else if (flag == "--seed" && number >= 0) {
      settings.model.seed = static_cast<std::uint64_t>(number);
    } else if (flag == "--duration" && number > 0) {
      duration = number;
    } else {
      return Usage(("unknown option or value out of range: " + std::string(flag)).c_str());
    }
  }
  SimulatedValveTerminal terminal(settings);
  if (const plexus::Status status = terminal.Start(); !status.ok()) {
    std::fprintf(stderr, "hand_valve_sim: %s\n", status.message().c_str());
    return 1;
  }
  std::signal(SIGINT, [](int) { stop = 1; });
  std::signal(SIGTERM, [](int) { stop = 1; });
  std::printf("hand_valve_sim: PTP v1 terminal on %s:%u\n", settings.address.c_str(),
              terminal.port());
  std::fflush(stdout);
  const auto started = std::chrono::steady_clock::now();
  while (stop == 0 && (duration < 0 || std::chrono::steady_clock::now() - started <
                                           std::chrono::duration<double>(duration))) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  terminal.Stop();
  if (log != nullptr) std::fclose(log);
  const auto counters = terminal.counters();
  std::printf(
      "hand_valve_sim: %llu setpoints, %llu configs, %llu refused, %llu stale, %llu "
      "watchdog trips\n",
      static_cast<unsigned long long>(counters.setpoints),
      static_cast<unsigned long long>(counters.configs),
      static_cast<unsigned long long>(counters.refused),
      static_cast<unsigned long long>(counters.stale_dropped),
      static_cast<unsigned long long>(counters.watchdog_trips));
  return 0;
}
