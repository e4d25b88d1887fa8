// The per-process registry of CANopen networks and the node links (network.h).
#include "canopen/network/network.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <mutex>
#include <utility>

namespace plexus::canopen {

NodeLink::NodeLink(NodeId node, std::string owner, const NodeLinkOptions& options)
    : node_(node),
      owner_(std::move(owner)),
      inbox_(std::max<std::size_t>(options.inbox_frames, 1)),
      monitored_(options.heartbeat_consumer_time > 0),
      consumer_(node, options.heartbeat_consumer_time, 0) {}

std::optional<can::Frame> NodeLink::Pop() {
  if (size_ == 0) return std::nullopt;
  const can::Frame frame = inbox_[head_];
  head_ = (head_ + 1) % inbox_.size();
  --size_;
  return frame;
}

bool NodeLink::Push(const can::Frame& frame) {
  if (size_ == inbox_.size()) {
    ++inbox_dropped_;
    return false;
  }
  inbox_[(head_ + size_++) % inbox_.size()] = frame;
  return true;
}

can::SendResult NodeLink::Send(const can::Frame& frame, TimeNs now) {
  if (bus_ == nullptr) return can::SendResult::kBusOff;
  return bus_->Send(frame, now);
}

namespace {

std::mutex registry_mutex;
// An object, not a pointer to a heap one: the host unloads the plugin once its components are
// gone, and a heap map whose only pointer was in the unloaded library is a leak (LeakSanitizer).
// Every Network belongs to a component, so none is left when the library's statics go.
std::map<std::string, std::weak_ptr<Network>, std::less<>>& Registry() {
  static std::map<std::string, std::weak_ptr<Network>, std::less<>> registry;
  return registry;
}

}  // namespace

std::shared_ptr<Network> Network::Get(std::string_view bus_url) {
  const std::string_view key = KeyOf(bus_url);
  const std::lock_guard<std::mutex> lock(registry_mutex);
  auto& registry = Registry();
  auto found = registry.find(key);
  if (found != registry.end()) {
    if (std::shared_ptr<Network> network = found->second.lock()) return network;
  }
  auto network = std::make_shared<Network>(std::string(key));
  registry.insert_or_assign(std::string(key), network);
  return network;
}

Network::~Network() {
  DetachBus();
  const std::lock_guard<std::mutex> lock(registry_mutex);
  auto& registry = Registry();
  auto found = registry.find(key_);
  if (found != registry.end() && found->second.expired()) registry.erase(found);
}

Status Network::AttachBus(std::unique_ptr<can::Bus> bus, std::string owner) {
  if (bus_ != nullptr) {
    return Status::FailedPrecondition("bus " + key_ + " already has a master, \"" + bus_owner_ +
                                      "\"; \"" + owner + "\" cannot be a second one (one " +
                                      "canopen/Master per bus)");
  }
  bus_ = std::move(bus);
  bus_owner_ = std::move(owner);
  for (NodeLink* link : ordered_) link->SetBus(bus_.get(), bus_->url());
  return Status::Ok();
}

void Network::DetachBus() {
  for (NodeLink* link : ordered_) link->SetBus(nullptr, {});
  bus_.reset();
  bus_owner_.clear();
}

Result<NodeLink*> Network::Attach(int node_id, std::string owner, const NodeLinkOptions& options) {
  PLEXUS_RETURN_IF_ERROR(CheckNodeId(node_id));
  const auto node = static_cast<NodeId>(node_id);
  if (links_[node] != nullptr) {
    return Status::FailedPrecondition("node " + std::to_string(node_id) + " on bus " + key_ +
                                      " is already driven by \"" + links_[node]->owner() +
                                      "\"; \"" + owner + "\" needs another node_id");
  }
  std::vector<std::uint32_t> cob_ids = options.cob_ids;
  if (cob_ids.empty()) {
    for (Service service : {Service::kEmcy, Service::kTpdo1, Service::kTpdo2, Service::kTpdo3,
                            Service::kTpdo4, Service::kSdoResponse, Service::kHeartbeat}) {
      cob_ids.push_back(CobId(service, node));
    }
  }
  for (std::uint32_t cob_id : cob_ids) {
    if (cob_id >= routes_.size()) {
      return Status::InvalidArgument("node " + std::to_string(node_id) + " on bus " + key_ +
                                     ": COB-ID " + std::to_string(cob_id) +
                                     " is not an 11-bit identifier");
    }
    if (const NodeId other = routes_[cob_id]; other != 0 && other != node) {
      return Status::FailedPrecondition(CobIdResource(key_, cob_id) + " is transmitted by node " +
                                        std::to_string(other) + " (\"" + links_[other]->owner() +
                                        "\"); \"" + owner + "\" (node " + std::to_string(node_id) +
                                        ") needs another");
    }
  }
  for (std::uint32_t cob_id : cob_ids) routes_[cob_id] = node;
  links_[node] = std::make_unique<NodeLink>(node, std::move(owner), options);
  if (bus_ != nullptr) links_[node]->SetBus(bus_.get(), bus_->url());
  Reorder();
  return links_[node].get();
}

void Network::Detach(NodeId node) {
  for (NodeId& route : routes_) {
    if (route == node) route = 0;
  }
  links_[node].reset();
  Reorder();
}

void Network::Reorder() {
  ordered_.clear();
  for (const std::unique_ptr<NodeLink>& link : links_) {
    if (link != nullptr) ordered_.push_back(link.get());
  }
}

}  // namespace plexus::canopen
