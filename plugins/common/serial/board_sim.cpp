#include "common/serial/board_sim.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <thread>

namespace plexus::serial {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

Result<BoardSimOptions> ParseBoardSimOptions(int argc, char** argv,
                                             std::span<const BoardSimFlag> extra) {
  BoardSimOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) return Status::InvalidArgument(flag + " needs a value");
    if (flag == "--link") {
      options.link = argv[++i];
      continue;
    }
    const BoardSimFlag* own = nullptr;
    for (const BoardSimFlag& candidate : extra) {
      if (flag == candidate.name) own = &candidate;
    }
    const bool negative_ok = own != nullptr && own->negative_ok;
    char* end = nullptr;
    const double value = std::strtod(argv[++i], &end);
    if (*end != '\0' || !std::isfinite(value) || (value < 0 && !negative_ok)) {
      return Status::InvalidArgument(flag + " takes a number" + (negative_ok ? "" : " >= 0") +
                                     ", not \"" + argv[i] + "\"");
    }
    if (own != nullptr)
      *own->value = value;
    else if (flag == "--duration")
      options.duration = value;
    else if (flag == "--seed")
      options.seed = static_cast<std::uint64_t>(value);
    else if (flag == "--corrupt-every")
      options.corrupt_every = static_cast<int>(value);
    else if (flag == "--silent-at")
      options.silent_at = value;
    else if (flag == "--silent-for")
      options.silent_for = value;
    else if (flag == "--reset-at")
      options.reset_at = value;
    else if (flag == "--hangup-at")
      options.hangup_at = value;
    else {
      std::string known = "--link --duration --seed";
      for (const BoardSimFlag& candidate : extra) known += std::string(" ") + candidate.name;
      return Status::InvalidArgument("unknown flag " + flag + "; flags: " + known +
                                     " --corrupt-every --silent-at --silent-for --reset-at "
                                     "--hangup-at");
    }
  }
  return options;
}

int BoardSimUsage(const char* program, const char* extra_usage, const std::string& problem) {
  std::fprintf(stderr,
               "%s: %s\nusage: %s [--link PATH] [--duration S] [--seed N] %s [--corrupt-every N] "
               "[--silent-at S --silent-for S] [--reset-at S] [--hangup-at S]\n",
               program, problem.c_str(), program, extra_usage);
  return 2;
}

Status AnnounceBoardDevice(const char* program, const BoardSimOptions& options,
                           const std::string& device) {
  std::printf("%s\n", device.c_str());
  std::fflush(stdout);
  if (options.link.empty()) return Status::Ok();
  const std::string temporary = options.link + ".new";
  std::error_code failed;
  std::filesystem::remove(temporary, failed);
  std::filesystem::create_symlink(device, temporary, failed);
  if (!failed) std::filesystem::rename(temporary, options.link, failed);
  if (!failed) return Status::Ok();
  const std::string message = std::string(program) + ": cannot link " + options.link + " to " +
                              device + ": " + failed.message();
  std::fprintf(stderr, "%s\n", message.c_str());
  return Status::Unavailable(message);
}

void ServeBoardSim(const char* program, const BoardSimOptions& options, const std::string& device,
                   std::chrono::nanoseconds period, const BoardSimHooks& hooks) {
  std::fprintf(stderr, "%s: ready on %s\n", program, device.c_str());
  const Clock::time_point start = Clock::now();
  std::optional<Clock::time_point> host_start;
  bool reset_done = false;
  for (std::int64_t k = 0;; ++k) {
    const Clock::time_point tick = start + k * period;
    std::this_thread::sleep_until(tick);
    const double t = std::chrono::duration<double>(tick - start).count();
    if (t >= options.duration) break;
    if (!host_start) host_start = hooks.host_started(tick);
    // The faults' time; before the host's first sign of life none is due.
    const double host_t = host_start ? std::chrono::duration<double>(tick - *host_start).count()
                                     : -std::numeric_limits<double>::infinity();
    const auto due = [&](const std::optional<double>& at) { return at && host_t >= *at; };
    if (due(options.hangup_at)) {
      hooks.hangup();
      break;
    }
    if (!reset_done && due(options.reset_at)) {
      hooks.reset();
      reset_done = true;
    }
    hooks.tick(k, t, due(options.silent_at) && host_t < *options.silent_at + options.silent_for);
  }
  if (!options.link.empty()) {
    std::error_code ignored;
    std::filesystem::remove(options.link, ignored);  // unplugged
  }
}

}  // namespace plexus::serial
