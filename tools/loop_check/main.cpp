// plexus_loop_check: crossover, phase margin and phase slope of a fractional-order PI on a
// first-order or motor plant, and optionally its Bode table (README.md).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli/arguments.h"
#include "std/fractional_pi/loop_analysis.h"

namespace {

using plexus::cli::kExitBadArguments;
using plexus::cli::kExitFailed;
using plexus::cli::kExitOk;
using plexus::cli::OptionSpec;
using plexus::std_blocks::FractionalPiGains;
using plexus::std_blocks::Plant;

int Run(int argc, char** argv) {
  const std::vector<OptionSpec> options = {
      {"kp", "KP", "proportional gain (>= 0)"},
      {"ki", "KI", "fractional integral gain (>= 0)"},
      {"lambda", "LAMBDA", "order of the integral, 0 < lambda < 2 (the paper's ei is -lambda)"},
      {"plant", "first_order|motor", "k / (tau s + 1), or pole / (s + pole) * k_enc / s"},
      {"k", "K", "first_order: gain"},
      {"tau", "TAU", "first_order: time constant, s (> 0)"},
      {"pole", "A", "motor: pole of the velocity loop, rad/s (> 0)"},
      {"k-enc", "K_ENC", "motor: encoder gain"},
      {"bode", "", "also print the Bode table as CSV (w, magnitude dB, phase deg)"},
      {"from", "W", "--bode: lowest frequency, rad/s (default crossover / 100)"},
      {"to", "W", "--bode: highest frequency, rad/s (default crossover * 100)"}};
  const auto parsed =
      plexus::cli::ParseArguments(std::vector<std::string>(argv + 1, argv + argc), options);
  const auto bad = [](const std::string& why) {
    std::cerr << "plexus_loop_check: " << why << "\n";
    return kExitBadArguments;
  };
  if (!parsed.ok()) return bad(parsed.message());
  if (parsed->help) {
    std::cout << plexus::cli::FormatHelp(
        "plexus_loop_check --kp KP --ki KI --lambda LAMBDA --plant first_order --k K --tau TAU\n"
        "       plexus_loop_check --kp KP --ki KI --lambda LAMBDA --plant motor --pole A "
        "--k-enc K_ENC",
        "Prints the gain crossover frequency, the phase margin and the phase slope at the\n"
        "crossover of C(s) = kp + ki s^-lambda on the plant (std/FractionalPi's README, "
        "\"Loop analysis\").",
        options);
    return kExitOk;
  }
  // Every number the chosen plant needs, named in the message when missing or malformed.
  const auto number = [&](const std::string& name) -> std::optional<double> {
    const std::optional<std::string> text = parsed->Value(name);
    if (!text) return std::nullopt;
    return plexus::cli::ParseDouble(*text);
  };
  for (const char* name : {"kp", "ki", "lambda"}) {
    if (!number(name)) return bad("--" + std::string(name) + " needs a number");
  }
  const FractionalPiGains gains{*number("kp"), *number("ki"), *number("lambda")};
  if (gains.kp < 0 || gains.ki < 0) return bad("--kp and --ki must be >= 0");
  if (!(gains.lambda > 0 && gains.lambda < 2)) {
    return bad("--lambda must lie strictly between 0 and 2");
  }
  const std::string kind = parsed->Value("plant").value_or("");
  std::optional<Plant> plant;
  if (kind == "first_order") {
    if (!number("k") || !number("tau")) return bad("--plant first_order needs --k and --tau");
    if (!(*number("tau") > 0)) return bad("--tau must be > 0");
    plant = Plant::FirstOrder(*number("k"), *number("tau"));
  } else if (kind == "motor") {
    if (!number("pole") || !number("k-enc")) return bad("--plant motor needs --pole and --k-enc");
    if (!(*number("pole") > 0)) return bad("--pole must be > 0");
    plant = Plant::Motor(*number("pole"), *number("k-enc"));
  } else {
    return bad("--plant must be first_order or motor" +
               (kind.empty() ? std::string() : " (not " + kind + ")"));
  }
  const std::optional<plexus::std_blocks::LoopMargins> margins =
      plexus::std_blocks::AnalyseLoop(gains, *plant);
  if (!margins) {
    std::cerr << "plexus_loop_check: |L(jw)| does not cross 1 between 1e-6 and 1e6 rad/s\n";
    return kExitFailed;
  }
  std::printf("crossover_rad_s %.6g\nphase_margin_deg %.6g\n", margins->crossover,
              margins->phase_margin_deg);
  std::printf("phase_slope_deg_per_decade %.6g\nphase_slope_deg_per_rad_s %.6g\n",
              margins->phase_slope_deg_per_decade, margins->phase_slope_per_rad_s);
  if (parsed->Has("bode")) {
    const double from = number("from").value_or(margins->crossover / 100);
    const double to = number("to").value_or(margins->crossover * 100);
    if (!(from > 0 && to > from)) return bad("--bode needs 0 < --from < --to");
    std::printf("w_rad_s,magnitude_db,phase_deg\n");
    // 20 points per decade, both ends included.
    const int points = static_cast<int>(std::ceil(20 * std::log10(to / from)));
    for (int i = 0; i <= points; ++i) {
      const double w = from * std::pow(to / from, static_cast<double>(i) / points);
      const std::complex<double> s(0.0, w);
      const double magnitude =
          std::abs(plexus::std_blocks::FractionalPiResponse(gains, s) * plant->Response(s));
      std::printf("%.6g,%.6g,%.6g\n", w, 20 * std::log10(magnitude),
                  plexus::std_blocks::OpenLoopPhaseDeg(gains, *plant, w));
    }
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return Run(argc, argv); }
