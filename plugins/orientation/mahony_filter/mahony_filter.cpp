#include "orientation/mahony_filter/mahony_filter.h"

#include <string>

namespace plexus::orientation {

Status MahonyComponent::CheckParameters() const {
  if (variant_ == MahonyVariant::kStandard || (kp_ == kDefaultKp && ki_ == kDefaultKi)) {
    return Status::Ok();
  }
  return Status::InvalidArgument(
      std::string(kp_ != kDefaultKp ? "kp" : "ki") + ": variant " + ChoiceName(variant_) +
      " runs the SparkFun library's fixed gains (Kp 10, Ki 0); kp and ki apply to variant "
      "standard only (variant standard with kp 10 and ki 0 is the published filter at the "
      "paper's gain)");
}

Result<std::unique_ptr<OrientationEstimator>> MahonyComponent::MakeEstimator(
    const ConfigureContext&) {
  const bool sparkfun = variant_ != MahonyVariant::kStandard;
  return std::unique_ptr<OrientationEstimator>(
      std::make_unique<MahonyFilter>(MahonyOptions{.kp = sparkfun ? kSparkFunKp : kp_,
                                                   .ki = sparkfun ? kSparkFunKi : ki_,
                                                   .use_magnetometer = use_magnetometer_,
                                                   .variant = variant_}));
}

}  // namespace plexus::orientation
