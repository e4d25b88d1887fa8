// The supervisor's DDS side: a participant of its own and, for every exported output of the
// supervised host that declares a safe value, a writer with the topic's QoS that stays disabled
// (nothing new shows up among the topic's writers while the host lives) until the host dies.
// Then Publish() enables them all and writes the safe values, again and again for a while, so
// that readers that match the new writers late, or read best effort, get them too.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "graph/graph_spec.h"
#include "plexus/result.h"
#include "plexus/status.h"
#include "plexus/type_support.h"
#include "util/dds_security.h"

namespace plexus::internal {

struct StandbyTopic {
  std::string name;
  const TypeSupport* type = nullptr;
  graph::QosSpec qos;
  const void* safe_value = nullptr;  // of `type`; must outlive the StandbyWriters
};

struct StandbyReport {
  std::string topic;
  int readers = 0;            // readers matched when publishing ended
  bool acknowledged = false;  // reliable: every matched reader acknowledged the safe value
};

struct StandbyOutcome {
  std::chrono::steady_clock::time_point first_written;  // all safe values, the first time
  std::vector<StandbyReport> topics;
};

class StandbyWriters {
 public:
  static Result<std::unique_ptr<StandbyWriters>> Create(int domain_id,
                                                        const std::string& graph_name,
                                                        const DiscoverySpec& discovery,
                                                        const SecuritySpec& security,
                                                        std::vector<StandbyTopic> topics);
  ~StandbyWriters();
  StandbyWriters(const StandbyWriters&) = delete;
  StandbyWriters& operator=(const StandbyWriters&) = delete;

  // Enables the writers and writes every safe value every 10 ms for `repeat_ns`, then waits
  // (at most a second) until reliable readers acknowledged it.
  StandbyOutcome Publish(TimeNs repeat_ns);

 private:
  struct Impl;
  explicit StandbyWriters(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace plexus::internal
