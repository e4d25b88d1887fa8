#include "hand/sensor_hub/hub_clock.h"

#include <algorithm>
#include <cmath>

namespace plexus::hand::hub {

HubClock::HubClock(const Settings& settings)
    : settings_(settings),
      bucket_us_(static_cast<std::uint64_t>(std::max(settings.bucket_s, 1e-3) * 1e6)) {
  settings_.buckets = std::clamp<std::size_t>(settings.buckets, 1, kMaxBuckets);
}

void HubClock::Restart() {
  started_ = false;
  count_ = 0;
  head_ = 0;
  slope_ns_per_s_ = 0.0;
}

HubClock::Mapping HubClock::Observe(std::uint64_t hub_us, std::int64_t arrival_ns) {
  Mapping mapping;
  if (started_) {
    // Backwards, or ahead of what the host's clock allows since the last frame (at most
    // max_drift faster, plus a second for a last frame that was itself delayed): a new hub.
    const double host_elapsed_us = (arrival_ns - last_arrival_ns_) * 1e-3;
    const bool backwards = hub_us < last_hub_us_;
    const bool too_far = static_cast<double>(hub_us - last_hub_us_) >
                         host_elapsed_us * (1.0 + settings_.max_drift) + 1e6;
    if (backwards || (!backwards && too_far)) Restart();
  }
  const Point point{.hub_us = hub_us,
                    .offset_ns = arrival_ns - static_cast<std::int64_t>(hub_us) * 1000};
  const std::uint64_t bucket = hub_us / bucket_us_;
  if (!started_) {
    started_ = true;
    mapping.restarted = true;
    head_ = 0;
    count_ = 1;
    current_bucket_ = bucket;
    minima_[0] = point;
  } else if (bucket != current_bucket_) {
    head_ = (head_ + 1) % settings_.buckets;
    count_ = std::min(count_ + 1, settings_.buckets);
    current_bucket_ = bucket;
    minima_[head_] = point;
  } else if (point.offset_ns < minima_[head_].offset_ns) {
    minima_[head_] = point;
  }
  last_hub_us_ = hub_us;
  last_arrival_ns_ = arrival_ns;
  Fit();
  mapping.host_ns = std::min(ToHost(hub_us), arrival_ns);
  return mapping;
}

void HubClock::Fit() {
  // Least squares through the bucket minima, x in seconds from the oldest. The current bucket's
  // minimum may still be a delayed frame (the first of its bucket): once two buckets are
  // complete, only they are fitted.
  const std::size_t count = count_ >= 3 ? count_ - 1 : count_;
  const std::size_t newest =
      count_ >= 3 ? (head_ + settings_.buckets - 1) % settings_.buckets : head_;
  const std::size_t oldest = (newest + settings_.buckets - (count - 1)) % settings_.buckets;
  origin_us_ = minima_[oldest].hub_us;
  const auto x_of = [this](const Point& p) {
    return static_cast<double>(static_cast<std::int64_t>(p.hub_us - origin_us_)) * 1e-6;
  };
  double sx = 0, sy = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const Point& p = minima_[(oldest + i) % settings_.buckets];
    sx += x_of(p);
    sy += static_cast<double>(p.offset_ns - minima_[oldest].offset_ns);
  }
  const double n = static_cast<double>(count);
  const double mx = sx / n;
  const double my = sy / n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const Point& p = minima_[(oldest + i) % settings_.buckets];
    const double dx = x_of(p) - mx;
    sxx += dx * dx;
    sxy += dx * (static_cast<double>(p.offset_ns - minima_[oldest].offset_ns) - my);
  }
  // Two buckets at least, spanning half a bucket at least: else an offset alone.
  const double limit = settings_.max_drift * 1e9;
  slope_ns_per_s_ = count >= 2 && sxx > 0.25 * settings_.bucket_s * settings_.bucket_s / n
                        ? std::clamp(sxy / sxx, -limit, limit)
                        : 0.0;
  if (count < 2) {
    intercept_ns_ = static_cast<double>(minima_[oldest].offset_ns);
    return;
  }
  intercept_ns_ = static_cast<double>(minima_[oldest].offset_ns) + my - slope_ns_per_s_ * mx;
}

std::int64_t HubClock::ToHost(std::uint64_t hub_us) const {
  if (!started_) return static_cast<std::int64_t>(hub_us) * 1000;
  const double x = static_cast<double>(static_cast<std::int64_t>(hub_us - origin_us_)) * 1e-6;
  return static_cast<std::int64_t>(hub_us) * 1000 +
         std::llround(intercept_ns_ + slope_ns_per_s_ * x);
}

}  // namespace plexus::hand::hub
