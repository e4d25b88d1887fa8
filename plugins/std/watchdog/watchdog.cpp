#include "std/watchdog/watchdog.h"

namespace plexus::std_blocks {

Watchdog::Watchdog()
    : timeout_(DeclareReal("timeout",
                           {.default_value = 0.1,
                            .min = 1e-6,
                            .unit = "s",
                            .doc = "an alive topic without a sample for longer than this trips"})),
      startup_grace_(DeclareReal(
          "startup_grace", {.default_value = 0.0,
                            .min = 0.0,
                            .unit = "s",
                            .doc = "extra time an alive topic never heard from has after the "
                                   "first step (a sensor calibrating before its first sample)"})),
      // Either may be left unbound; Configure() wants one of them bound.
      alive_(DeclareAnyInputs("alive", {.doc = "topics that must keep coming, any type",
                                        .required = false,
                                        .direct_feedthrough = false})),
      trip_(DeclareAnyInputs("trip", {.doc = "topics whose every sample trips (fault topics), any "
                                             "type",
                                      .required = false,
                                      .direct_feedthrough = false})),
      reset_(DeclareInput<msg::Flag>(
          "reset", {.doc = "a rising edge clears the trip once every alive topic is fresh",
                    .required = false})),
      tripped_(DeclareOutput<msg::Flag>(
          "tripped", {.doc = "true from a trip until a reset; every step",
                      // A watchdog that itself failed must not let the drives run on.
                      .safe_value = [] {
                        msg::Flag flag;
                        flag.value(true);
                        return flag;
                      }()})) {
  SetPeriodicTrigger(kDefaultRateHz);
}

Status Watchdog::Configure(const ConfigureContext&) {
  if (alive_.size() + trip_.size() == 0) {
    return Status::Error(
        "no topic to watch: bind at least one topic to input \"alive\" (must keep coming) or "
        "\"trip\" (any sample trips)");
  }
  timeout_ns_ = SecondsToNs(timeout_);
  grace_ns_ = SecondsToNs(startup_grace_);
  return Status::Ok();
}

Status Watchdog::Activate() {
  started_ = false;
  is_tripped_ = false;
  reset_level_ = false;
  return Status::Ok();
}

const AnyInput* Watchdog::SilentInput(TimeNs now) const {
  for (std::size_t i = 0; i < alive_.size(); ++i) {
    const AnyInput& input = alive_[i];
    const TimeNs since = input.HasValue() ? input.LatestTimeNs() : started_at_ + grace_ns_;
    if (now - since > timeout_ns_) return &input;
  }
  return nullptr;
}

void Watchdog::Trip() {
  is_tripped_ = true;
  ++trips_;
}

StepResult Watchdog::Step(const StepContext& context) {
  const TimeNs now = context.now_ns;
  if (!started_) {
    started_ = true;
    started_at_ = now;
  }
  for (std::size_t i = 0; i < alive_.size(); ++i) alive_[i].ForEachNew([](const void*, TimeNs) {});
  for (std::size_t i = 0; i < trip_.size(); ++i) {
    AnyInput& input = trip_[i];
    if (input.ForEachNew([](const void*, TimeNs) {}) > 0 && !is_tripped_) {
      Trip();
      log().Error("tripped: a sample on %s (input trip) (trip %llu)", input.topic_name().c_str(),
                  static_cast<unsigned long long>(trips_));
    }
  }
  const AnyInput* silent = SilentInput(now);
  if (silent != nullptr && !is_tripped_) {
    Trip();
    const TimeNs since = silent->HasValue() ? silent->LatestTimeNs() : started_at_;
    log().Error("tripped: %s (input alive) %s for %.3f s, timeout %.3f s (trip %llu)",
                silent->topic_name().c_str(), silent->HasValue() ? "silent" : "never heard",
                NsToSeconds(now - since), timeout_, static_cast<unsigned long long>(trips_));
  }
  reset_.ForEachNew([&](const msg::Flag& flag) {
    if (flag.value() && !reset_level_ && is_tripped_) {
      if (silent != nullptr) {
        log().Warn("reset refused: %s (input alive) is still silent", silent->topic_name().c_str());
      } else {
        is_tripped_ = false;
        log().Info("reset: every alive topic is fresh");
      }
    }
    reset_level_ = flag.value();
  });
  msg::Flag out;  // stamped with the graph time by the topic
  out.value(is_tripped_);
  tripped_.Write(out);
  return StepResult::kOk;
}

}  // namespace plexus::std_blocks
