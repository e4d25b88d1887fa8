// File: std/common/checks.h
//
// Checks shared by several components, worded the same way everywhere.
#pragma once

#include <string>

#include "plexus/log.h"
#include "plexus/parameters.h"
#include "plexus/status.h"
#include "plexus/time.h"

namespace plexus::std_blocks {

// Refuses unless lower < upper: "output_min (2) must be less than output_max (1)".
inline Status RequireLess(const std::string& lower_name, double lower,
                          const std::string& upper_name, double upper) {
  if (lower < upper) return Status::Ok();
  return Status::Error(lower_name + " (" + FormatParameterValue(lower) + ") must be less than " +
                       upper_name + " (" + FormatParameterValue(upper) + ")");
}

// For Step(): false, after logging why, when the step's measured interval is not positive. A
// clock that stood still or ran backwards is a host fault; integrating over it would be wrong
// (and dividing by it undefined).
inline bool CheckTimeAdvanced(const Logger& log, const StepContext& context) {
  if (context.dt_ns > 0) return true;
  log.Error("time did not advance since the previous step (dt = %lld ns)",
            static_cast<long long>(context.dt_ns));
  return false;
}

}  // namespace plexus::std_blocks
