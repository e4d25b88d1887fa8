#include "orientation/finger_mekf_filter/finger_mekf_filter.h"

#include <string>

#include "orientation/estimator_component/message_conversion.h"
#include "orientation/estimator_component/stamp_window.h"
#include "orientation/mekf_filter/mekf_filter.h"
#include "orientation/mekf_filter/mekf_parameters.h"

namespace plexus::orientation {

namespace {

constexpr std::array<const char*, kSegmentCount> kSegmentNames = {"palm", "lower", "upper"};

}  // namespace

FingerMekfComponent::FingerMekfComponent()
    : gyr_noise_rad_s_(DeclareRealArray("gyr_noise_rad_s", mekf_parameters::GyrNoise())),
      acc_noise_m_s2_(DeclareReal("acc_noise_m_s2", mekf_parameters::AccNoise())),
      mag_noise_(DeclareReal("mag_noise", mekf_parameters::MagNoise())),
      use_magnetometer_(DeclareBool("use_magnetometer", mekf_parameters::UseMagnetometer())),
      magnetometer_heading_only_(
          DeclareBool("magnetometer_heading_only", mekf_parameters::MagnetometerHeadingOnly())),
      initialization_samples_(
          DeclareInteger("initialization_samples", mekf_parameters::InitializationSamples())),
      min_calibration_(DeclareInteger("min_calibration", mekf_parameters::MinCalibration())),
      max_field_norm_deviation_(
          DeclareReal("max_field_norm_deviation", mekf_parameters::MaxFieldNormDeviation())),
      max_field_dip_deviation_rad_(
          DeclareReal("max_field_dip_deviation_rad", mekf_parameters::MaxFieldDipDeviation())),
      max_gyr_jump_rad_s_(DeclareReal("max_gyr_jump_rad_s", mekf_parameters::MaxGyrJump())),
      max_rate_for_acc_rad_s_(
          DeclareReal("max_rate_for_acc_rad_s", mekf_parameters::MaxRateForAcc())),
      max_acc_norm_deviation_m_s2_(
          DeclareReal("max_acc_norm_deviation_m_s2", mekf_parameters::MaxAccNormDeviation("9.81"))),
      max_neighbour_acc_norm_difference_m_s2_(DeclareReal(
          "max_neighbour_acc_norm_difference_m_s2",
          {.default_value = 0.5,
           .min = 0.0,
           .allow_infinite = true,
           .unit = "m/s^2",
           .doc = "(5) largest difference of the two phalanges' specific force norms; beyond it "
                  "the one further from g is not used; inf turns the check off"})),
      substituted_gyr_std_rad_s_(DeclareReal(
          "substituted_gyr_std_rad_s",
          {.default_value = 1.0,
           .min = 0.0,
           .unit = "rad/s",
           .doc = "standard deviation per axis of the other phalanx's rate taken for a rejected "
                  "gyroscope (the joint's rate it misses)"})),
      stuck_samples_(DeclareInteger(
          "stuck_samples",
          {.default_value = 4,
           .min = 2,
           .max = 100000,
           .doc = "not the paper's: a sensor whose gyroscope and accelerometer readings are "
                  "bit-identical in this many samples in a row is stuck and neither is used "
                  "(a live sensor's noise changes them); 100000 turns the check off in practice"})),
      max_gap_s_(DeclareReal(
          "max_gap_s", {.default_value = 0.1,
                        .min = 1e-6,
                        .unit = "s",
                        .doc = "longest interval between two updates' stamps that is integrated; "
                               "a longer one, or a stamp that goes back, starts the filter over"})),
      max_stamp_skew_s_(DeclareReal("max_stamp_skew_s", stamp_window::MaxStampSkew())),
      frame_span_s_(DeclareReal("frame_span_s", stamp_window::FrameSpan())),
      run_palm_(DeclareBool(
          "run_palm",
          {.default_value = true,
           .doc = "false: the palm's filter is not run and estimate_palm and diagnostics_palm "
                  "stay silent (another finger's filter gives the palm's estimate); the "
                  "phalanges' estimates are the same"})),
      checks_(DeclareOutput<msg::FingerChecks>(
          "checks", {.doc = "what criterion (5), the stuck-sensor check and the gyroscope "
                            "rule decided per segment, stamped with the palm sample's stamp"})) {
  for (std::size_t s = 0; s < kSegmentCount; ++s) {
    const std::string name = kSegmentNames[s];
    imu_[s] = &DeclareInput<msg::ImuSample>(
        "imu_" + name, {.doc = "the " + name +
                               " segment's IMU samples, sensor frame; an update "
                               "takes the three inputs' samples of one stamp"});
    estimate_[s] = &DeclareOutput<msg::OrientationEstimate>(
        "estimate_" + name, {.doc = "its sensor-to-earth orientation, East-North-Up, with the "
                                    "covariance, stamped with its own sample's stamp"});
    diagnostics_[s] = &DeclareOutput<msg::OrientationDiagnostics>(
        "diagnostics_" + name, {.doc = "which of its sensors the update used and why any was "
                                       "refused (criteria 1-4), stamped as the estimate"});
  }
  // The palm's: a silent phalanx must not stop the filter. Phalanx samples that come after the
  // palm's (over DDS) are paired at its next one.
  SetInputTrigger(*imu_[static_cast<std::size_t>(Segment::kPalm)]);
}

Status FingerMekfComponent::CheckParameters() const {
  return stamp_window::Check(max_stamp_skew_s_, frame_span_s_);
}

Status FingerMekfComponent::Configure(const ConfigureContext&) {
  PLEXUS_RETURN_IF_ERROR(CheckParameters());
  MekfOptions mekf{
      .gyr_noise_rad_s = {gyr_noise_rad_s_[0], gyr_noise_rad_s_[1], gyr_noise_rad_s_[2]},
      .acc_noise_m_s2 = acc_noise_m_s2_,
      .mag_noise = mag_noise_,
      .use_magnetometer = use_magnetometer_,
      .magnetometer_heading_only = magnetometer_heading_only_,
      .initialization_samples = static_cast<int>(initialization_samples_)};
  mekf.plausibility.min_calibration = static_cast<std::uint8_t>(min_calibration_);
  mekf.plausibility.max_field_norm_deviation = max_field_norm_deviation_;
  mekf.plausibility.max_field_dip_deviation_rad = max_field_dip_deviation_rad_;
  mekf.plausibility.max_gyr_jump_rad_s = max_gyr_jump_rad_s_;
  mekf.plausibility.max_rate_for_acc_rad_s = max_rate_for_acc_rad_s_;
  mekf.plausibility.max_acc_norm_deviation_m_s2 = max_acc_norm_deviation_m_s2_;
  finger_.emplace(FingerMekfOptions{
      .mekf = mekf,
      .max_neighbour_acc_norm_difference_m_s2 = max_neighbour_acc_norm_difference_m_s2_,
      .substituted_gyr_std_rad_s = substituted_gyr_std_rad_s_,
      .stuck_samples = static_cast<int>(stuck_samples_),
      .run_palm = run_palm_});
  max_gap_ns_ = static_cast<std::uint64_t>(SecondsToNs(max_gap_s_));
  stamp_window::Apply(max_stamp_skew_s_, frame_span_s_, matcher_);
  return Status::Ok();
}

Status FingerMekfComponent::Activate() {
  started_ = false;
  matcher_.Clear();
  discontinuities_ = 0;
  return Status::Ok();
}

bool FingerMekfComponent::Start(const FingerSamples& samples) {
  // As orientation/Mekf: without a direction of gravity the start would be an unflagged guess.
  for (const ImuSample& sample : samples) {
    if (!sample.acc_m_s2.allFinite() || !(sample.acc_m_s2.squaredNorm() > 0.0)) return false;
  }
  finger_->Initialize(samples);
  zero_rates_ = {};
  return true;
}

StepResult FingerMekfComponent::Step(const StepContext&) {
  for (std::size_t s = 0; s < kSegmentCount; ++s) {
    imu_[s]->ForEachNew([this, s](const msg::ImuSample& sample) { matcher_.Push(s, sample); });
  }
  while (matcher_.Pop(matched_, present_)) Process(matched_, present_);
  return StepResult::kOk;
}

void FingerMekfComponent::Process(const std::array<msg::ImuSample, kSegmentCount>& messages,
                                  const std::array<bool, kSegmentCount>& present) {
  // The palm's stamp times the update: each sensor's interval is its own only up to the hub's
  // read jitter.
  const std::uint64_t stamp_ns = messages[0].header().stamp_ns();
  if (started_ && stamp_ns == previous_stamp_ns_) return;
  FingerSamples samples;
  for (std::size_t s = 0; s < kSegmentCount; ++s) {
    if (present[s]) samples[s] = FromMessage(messages[s]);
  }
  if (started_ && (stamp_ns < previous_stamp_ns_ || stamp_ns - previous_stamp_ns_ > max_gap_ns_)) {
    ++discontinuities_;
    started_ = false;
  }
  if (!started_) {
    // Every segment starts from a sample of its own.
    started_ = present == std::array<bool, kSegmentCount>{true, true, true} && Start(samples);
  } else {
    finger_->Update(samples, present,
                    NsToSeconds(static_cast<TimeNs>(stamp_ns - previous_stamp_ns_)));
  }
  if (!started_) return;
  previous_stamp_ns_ = stamp_ns;
  Publish(messages, present);
}

void FingerMekfComponent::Publish(const std::array<msg::ImuSample, kSegmentCount>& messages,
                                  const std::array<bool, kSegmentCount>& present) {
  msg::FingerChecks checks;
  checks.header().stamp_ns(messages[0].header().stamp_ns());
  for (std::size_t s = 0; s < kSegmentCount; ++s) {
    if (s == 0 && !run_palm_) continue;
    // Each estimate carries the stamp of its own sample, a missing one the palm's.
    const std::uint64_t stamp_ns = messages[present[s] ? s : 0].header().stamp_ns();
    const Mekf& filter = finger_->Filter(static_cast<Segment>(s));
    estimate_[s]->Write(
        MakeEstimate(stamp_ns, filter.Orientation(), filter.OrientationCovariance()));
    const MekfDiagnostics& mekf = filter.Diagnostics();
    msg::OrientationDiagnostics diagnostics;
    FillMekfDiagnostics(mekf, diagnostics);
    diagnostics.header().stamp_ns(stamp_ns);
    diagnostics_[s]->Write(diagnostics);
    // The start runs no update: nothing was judged.
    const bool updated = mekf.updates > 0;
    const bool zero_rate = updated && mekf.VerdictOf(Sensor::kGyroscope) != Verdict::kUsed &&
                           mekf.interval == Interval::kIntegrated && !mekf.rate_substituted;
    if (zero_rate) ++zero_rates_[s];
    checks.neighbour_norm_rejected()[s] =
        updated && mekf.VerdictOf(Sensor::kAccelerometer) == Verdict::kNeighbourNorm;
    checks.neighbour_norm_rejections()[s] =
        mekf.Count(Sensor::kAccelerometer, Verdict::kNeighbourNorm);
    checks.rate_substituted()[s] = updated && mekf.rate_substituted;
    checks.rate_substitutions()[s] = mekf.substituted_rates;
    checks.zero_rate()[s] = zero_rate;
    checks.zero_rates()[s] = zero_rates_[s];
    checks.stuck()[s] = finger_->Stuck(static_cast<Segment>(s));
    checks.stuck_updates()[s] = finger_->StuckUpdates(static_cast<Segment>(s));
  }
  checks_.Write(checks);
}

}  // namespace plexus::orientation
