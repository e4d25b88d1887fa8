// File: orientation/finger_mekf_filter/finger_mekf_filter.h
//
// orientation/FingerMekf: one finger of the hand paper (finger_mekf/finger_mekf.h): the palm's,
// the lower phalanx's and the upper phalanx's IMU samples in, each segment's orientation and
// plausibility diagnostics out, and what the checks across the two phalanges decided. The three
// samples of an update are those with one stamp (a hub reads a finger's sensors together),
// paired by stamp_matcher.h whatever order and ticks they come in.
// README.md ("FingerMekf") lists its parameters and the choices.
#pragma once

#include <array>
#include <cstdint>
#include <numbers>
#include <optional>
#include <vector>

#include "orientation/estimator_component/stamp_matcher.h"
#include "orientation/finger_mekf/finger_mekf.h"
#include "plexus/component.h"
#include "plexus/msg/hand.h"
#include "plexus/msg/orientation.h"

namespace plexus::orientation {

class FingerMekfComponent final : public Component {
 public:
  FingerMekfComponent();

  Status CheckParameters() const override;
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;

  const Input<msg::ImuSample>& imu(Segment segment) const {
    return *imu_[static_cast<std::size_t>(segment)];
  }
  const Output<msg::OrientationEstimate>& estimate(Segment segment) const {
    return *estimate_[static_cast<std::size_t>(segment)];
  }
  const Output<msg::OrientationDiagnostics>& diagnostics(Segment segment) const {
    return *diagnostics_[static_cast<std::size_t>(segment)];
  }
  const Output<msg::FingerChecks>& checks() const { return checks_; }

  // Since activation: samples that found no partners of their stamp, phalanx samples missing
  // from an update (stamp_matcher.h), and discontinuities (a stamp that went back or a gap over
  // max_gap_s: the filter starts over).
  std::uint64_t unmatched_samples() const { return matcher_.dropped(); }
  std::uint64_t missing_samples() const { return matcher_.missing(); }
  std::uint64_t discontinuities() const { return discontinuities_; }

 private:
  bool Start(const FingerSamples& samples);
  void Process(const std::array<msg::ImuSample, kSegmentCount>& messages,
               const std::array<bool, kSegmentCount>& present);
  void Publish(const std::array<msg::ImuSample, kSegmentCount>& messages,
               const std::array<bool, kSegmentCount>& present);

  const std::vector<double>& gyr_noise_rad_s_;
  const double& acc_noise_m_s2_;
  const double& mag_noise_;
  const bool& use_magnetometer_;
  const bool& magnetometer_heading_only_;
  const std::int64_t& initialization_samples_;
  const std::int64_t& min_calibration_;
  const double& max_field_norm_deviation_;
  const double& max_field_dip_deviation_rad_;
  const double& max_gyr_jump_rad_s_;
  const double& max_rate_for_acc_rad_s_;
  const double& max_acc_norm_deviation_m_s2_;
  const double& max_neighbour_acc_norm_difference_m_s2_;
  const double& substituted_gyr_std_rad_s_;
  const std::int64_t& stuck_samples_;
  const double& max_gap_s_;
  const double& max_stamp_skew_s_;
  const double& frame_span_s_;
  const bool& run_palm_;
  std::array<Input<msg::ImuSample>*, kSegmentCount> imu_{};
  std::array<Output<msg::OrientationEstimate>*, kSegmentCount> estimate_{};
  std::array<Output<msg::OrientationDiagnostics>*, kSegmentCount> diagnostics_{};
  Output<msg::FingerChecks>& checks_;

  StampMatcher<msg::ImuSample, kSegmentCount> matcher_;
  std::array<msg::ImuSample, kSegmentCount> matched_{};
  std::array<bool, kSegmentCount> present_{};
  std::optional<FingerMekf> finger_;
  std::uint64_t max_gap_ns_ = 0;
  bool started_ = false;
  std::uint64_t previous_stamp_ns_ = 0;
  std::array<std::uint64_t, kSegmentCount> zero_rates_{};
  std::uint64_t discontinuities_ = 0;
};

}  // namespace plexus::orientation
