// hand_hub_sim: the simulated sensor hub (simulated_hub.h) as a program, for graphs run on the
// wall clock without the hand:
//   hand_hub_sim serial                 prints the PTY to give hand/SensorHub as serial:PATH
//   hand_hub_sim udp HOST_PORT          sends to 127.0.0.1:HOST_PORT (hand/SensorHub's
//                                       link udp:127.0.0.1:HOST_PORT), prints its own port
//   [--duration S] [--missing ID] [--stuck ID] [--reset-after S]
//   [--source bno055|resting] [--turn-rate RAD_S]
//   [--stimulus ID] [--stimulus-period S] [--stimulus-low RAD] [--stimulus-log FILE]
// The sensors are BNO055 register models (bno055_source.h: raw LSBs, CALIB_STAT, the chip's
// fusion) turning about up at --turn-rate (default 0: at rest), or --source resting's fixed
// readings. --stimulus bends sensor ID about its y axis (bno055_source.h, BendStimulus): from
// --stimulus-low (default 0) by 0.2 rad at 4 rad/s at the start of every --stimulus-period
// (default 0.5 s), back at its middle. --stimulus-log writes a line per move, for the latency
// benchmark (bench/hand_latency.sh): the CLOCK_MONOTONIC ns just after the first frame carrying
// it was sent, the direction (1 up, -1 back) and the frame's sample_counter.
// Runs until interrupted or for --duration seconds; prints what it sent when it ends.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "hand/sensor_hub/bno055_source.h"
#include "hand/sensor_hub/simulated_hub.h"

namespace {

volatile std::sig_atomic_t stop = 0;

int Usage() {
  std::fprintf(stderr,
               "usage: hand_hub_sim serial|udp HOST_PORT [--duration S] [--missing ID] "
               "[--stuck ID] [--reset-after S] [--source bno055|resting] [--turn-rate RAD_S] "
               "[--stimulus ID] [--stimulus-period S] [--stimulus-low RAD] "
               "[--stimulus-log FILE]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using plexus::hand::hub::SimulatedHub;
  if (argc < 2) return Usage();
  const std::string transport = argv[1];
  int next = 2;
  int host_port = 0;
  if (transport == "udp") {
    if (argc < 3) return Usage();
    host_port = std::atoi(argv[2]);
    next = 3;
  } else if (transport != "serial") {
    return Usage();
  }
  double duration = 0.0;
  double reset_after = 0.0;
  int missing = -1;
  int stuck = -1;
  std::string source = "bno055";
  double turn_rate = 0.0;
  int stimulus = -1;
  plexus::hand::hub::BendStimulus bend{.period_s = 0.5};
  std::string stimulus_log;
  for (int i = next; i + 1 < argc; i += 2) {
    const std::string option = argv[i];
    if (option == "--duration") {
      duration = std::atof(argv[i + 1]);
    } else if (option == "--reset-after") {
      reset_after = std::atof(argv[i + 1]);
    } else if (option == "--missing") {
      missing = std::atoi(argv[i + 1]);
    } else if (option == "--stuck") {
      stuck = std::atoi(argv[i + 1]);
    } else if (option == "--source") {
      source = argv[i + 1];
    } else if (option == "--turn-rate") {
      turn_rate = std::atof(argv[i + 1]);
    } else if (option == "--stimulus") {
      stimulus = std::atoi(argv[i + 1]);
    } else if (option == "--stimulus-period") {
      bend.period_s = std::atof(argv[i + 1]);
    } else if (option == "--stimulus-low") {
      bend.low_rad = std::atof(argv[i + 1]);
    } else if (option == "--stimulus-log") {
      stimulus_log = argv[i + 1];
    } else {
      return Usage();
    }
  }
  // Two moves a period, each with time to settle: a period under 4 moves' length is refused.
  if ((argc - next) % 2 != 0 || missing >= 11 || stuck >= 11 || stimulus >= 11 ||
      (source != "bno055" && source != "resting") ||
      (stimulus >= 0 && (source != "bno055" || !(bend.period_s >= 4 * bend.move_s))) ||
      (!stimulus_log.empty() && stimulus < 0)) {
    return Usage();
  }
  std::signal(SIGINT, [](int) { stop = 1; });
  std::signal(SIGTERM, [](int) { stop = 1; });
  SimulatedHub hub(
      transport == "udp" ? SimulatedHub::Transport::kUdp : SimulatedHub::Transport::kSerial,
      host_port);
  if (source == "bno055") {
    for (std::size_t id = 0; id < plexus::hand::kSensorCount; ++id) {
      auto chip = std::make_unique<plexus::hand::hub::Bno055Source>(id, turn_rate);
      if (static_cast<int>(id) == stimulus) chip->set_stimulus(bend);
      hub.set_source(id, std::move(chip));
    }
  }
  std::FILE* log = nullptr;
  if (!stimulus_log.empty()) {
    log = std::fopen(stimulus_log.c_str(), "w");
    if (log == nullptr) {
      std::fprintf(stderr, "hand_hub_sim: cannot write %s\n", stimulus_log.c_str());
      return 1;
    }
    std::fprintf(log, "# send_ns direction sample_counter\n");
    hub.set_frame_observer([log, detector = plexus::hand::hub::BendStimulusDetector(
                                     static_cast<std::size_t>(stimulus), bend)](
                               const plexus::hand::hub::ImuFrame& frame,
                               SimulatedHub::Clock::time_point sent) mutable {
      if (const int direction = detector.MoveStart(frame); direction != 0) {
        std::fprintf(log, "%lld %d %u\n",
                     static_cast<long long>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                sent.time_since_epoch())
                                                .count()),
                     direction, frame.sample_counter);
      }
    });
  }
  if (missing >= 0) hub.SetMissing(static_cast<std::size_t>(missing), true);
  if (stuck >= 0) hub.SetStuck(static_cast<std::size_t>(stuck), true);
  if (transport == "udp") {
    std::printf("hand_hub_sim: udp from 127.0.0.1:%d to 127.0.0.1:%d\n", hub.udp_port(), host_port);
  } else {
    std::printf("hand_hub_sim: serial:%s\n", hub.serial_path().c_str());
  }
  std::fflush(stdout);
  const auto started = std::chrono::steady_clock::now();
  bool reset_done = false;
  while (stop == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (reset_after > 0.0 && !reset_done && elapsed >= reset_after) {
      hub.Reset();
      reset_done = true;
    }
    if (duration > 0.0 && elapsed >= duration) break;
  }
  if (log != nullptr) {
    hub.set_frame_observer(nullptr);
    std::fclose(log);
  }
  std::printf("hand_hub_sim: %llu frames sent, %llu commands received, %llu damaged commands\n",
              static_cast<unsigned long long>(hub.frames_sent()),
              static_cast<unsigned long long>(hub.commands_received()),
              static_cast<unsigned long long>(hub.faults_received()));
  return 0;
}
