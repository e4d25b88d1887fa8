// File: orientation/estimator_component/stamp_window.h
//
// The two parameters of a StampMatcher's window (stamp_matcher.h) that orientation/FingerMekf and
// hand/JointAngles both declare, with one check: the same names, defaults and docs in one place.
// plugins/orientation/README.md, "FingerMekf", "Time", derives the values for a hub.
#pragma once

#include <cstdint>
#include <string>

#include "plexus/component.h"
#include "plexus/time.h"

namespace plexus::orientation::stamp_window {

inline RealParameter MaxStampSkew() {
  return {.default_value = 0.005,
          .min = 0.0,
          .unit = "s",
          .doc =
              "samples whose stamps are at most this far from their frame's middle (the "
              "palm's stamp plus frame_span_s / 2) make one instant; 0.005: half the period "
              "at 100 Hz, so that successive frames' windows tile time and never overlap"};
}

inline RealParameter FrameSpan() {
  return {.default_value = 0.0,
          .min = 0.0,
          .max = 1.0,
          .unit = "s",
          .doc =
              "how long after the palm's read a hub reads the last sensor of one frame (it "
              "reads them one after another and stamps each with its own read time); 0: all "
              "at once (hand/SimulatedHand); hand_hub_sim: 0.008 (0.8 ms a sensor)"};
}

// The window must hold the frame's first and last reads: skew >= span / 2.
inline Status Check(double max_stamp_skew_s, double frame_span_s) {
  if (max_stamp_skew_s >= frame_span_s / 2) return Status::Ok();
  return Status::InvalidArgument(
      "max_stamp_skew_s " + std::to_string(max_stamp_skew_s) +
      " s is less than half of "
      "frame_span_s " +
      std::to_string(frame_span_s) +
      " s: the palm's and the frame's last read could not both be within it of the frame's "
      "middle; valid: max_stamp_skew_s >= frame_span_s / 2 (and, to keep frames apart, at most "
      "half the period)");
}

inline void Apply(double max_stamp_skew_s, double frame_span_s, auto& matcher) {
  matcher.SetWindow(static_cast<std::uint64_t>(SecondsToNs(max_stamp_skew_s)),
                    static_cast<std::uint64_t>(SecondsToNs(frame_span_s)));
}

}  // namespace plexus::orientation::stamp_window
