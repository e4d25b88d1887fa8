// Google Benchmark of std/FractionalPi's law against std/Pid's (plugins/std): the cost of one
// control step of each discretisation, in the same closed loop (the soft neck's IMU loop,
// eq. 17 and 18, at Ts = 0.025 s; the plant integrated exactly inside the loop, the same for
// every controller). Ten repetitions of each; the medians are what
// plugins/std/fractional_pi/README.md reports.
//
// BM_Step/pid_law            PidLaw, an integer-order PI (kp 0.27, ki 1.49)
// BM_Step/grunwald_letnikov  FractionalPiLaw, Grünwald-Letnikov over `memory` samples
// BM_Step/oustaloup          FractionalPiLaw, Oustaloup with 2N + 1 sections
#include <benchmark/benchmark.h>

#include <cmath>

#include "std/fractional_pi/fractional_pi_law.h"
#include "std/pid/pid_law.h"

namespace plexus::bench {
namespace {

using std_blocks::FractionalPiLaw;
using std_blocks::PidLaw;

constexpr double kPeriod = 0.025;
constexpr double kPlantGain = 0.65;
const double kDecay = std::exp(-kPeriod / 0.156);

// One loop step: the controller's command for a square-wave reference, then the plant.
template <typename Controller>
void RunLoop(benchmark::State& state, Controller controller) {
  double y = 0.0;
  long n = 0;
  for (auto _ : state) {
    const double reference = (n++ / 400) % 2;
    const double u = controller(reference, y);
    y = kPlantGain * u + (y - kPlantGain * u) * kDecay;
    benchmark::DoNotOptimize(y);
  }
}

void BM_PidLaw(benchmark::State& state) {
  PidLaw law;
  const PidLaw::Gains gains{.kp = 0.2702503, .ki = 1.4920678};
  RunLoop(state, [&](double r, double y) { return law.Step(r, y, kPeriod, gains); });
}

void BM_FractionalPi(benchmark::State& state, FractionalPiLaw::Discretisation discretisation) {
  FractionalPiLaw law({.kp = 0.2702503,
                       .ki = 1.4920678,
                       .lambda = 0.9,
                       .discretisation = discretisation,
                       .memory = static_cast<std::size_t>(state.range(0)),
                       .oustaloup_order = static_cast<int>(state.range(0))});
  law.SetPeriod(kPeriod);
  RunLoop(state, [&](double r, double y) { return law.Step(r, y, kPeriod); });
}

void BM_GrunwaldLetnikov(benchmark::State& state) {
  BM_FractionalPi(state, FractionalPiLaw::Discretisation::kGrunwaldLetnikov);
}
void BM_Oustaloup(benchmark::State& state) {
  BM_FractionalPi(state, FractionalPiLaw::Discretisation::kOustaloup);
}

BENCHMARK(BM_PidLaw)->Name("BM_Step/pid_law")->Repetitions(10)->ReportAggregatesOnly(true);
BENCHMARK(BM_GrunwaldLetnikov)
    ->Name("BM_Step/grunwald_letnikov")
    ->ArgName("memory")
    ->Arg(100)
    ->Arg(static_cast<long>(FractionalPiLaw::kDefaultMemory))
    ->Arg(1000)
    ->Repetitions(10)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_Oustaloup)
    ->Name("BM_Step/oustaloup")
    ->ArgName("N")
    ->Arg(FractionalPiLaw::kDefaultOustaloupOrder)
    ->Arg(6)
    ->Repetitions(10)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace plexus::bench

BENCHMARK_MAIN();
