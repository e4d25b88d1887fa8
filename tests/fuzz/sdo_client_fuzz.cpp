// The SDO client (core/src/canopen/sdo_client.cpp) of node 1 on arbitrary responses to the
// uploads and downloads it is asked for (timeout 10 ms, 1 retry, 4 queued). The input is a run of
// operations, each a byte whose low 2 bits say what follows:
//   0 upload:    index (2, little-endian), subindex
//   1 download:  index (2), subindex, a length (1), then that many bytes of value (what is left)
//   2 response:  8 bytes on 0x581; the byte's high nibble is the DLC (above 8: 8)
//   3 time:      1 byte, milliseconds that pass
// after each of which every frame the client sends and every result are taken. At the end time
// runs on until every transfer is finished. Checked, as sdo_client.h promises: the client sends
// only 8-byte frames on 0x601; a request it accepts gets exactly one result, in order, for that
// request, after 1 to 2 attempts; a refused one is counted; every timed-out attempt and every
// malformed response (but a late or unexpected one) is followed by an abort frame; a done upload
// holds no more than kSdoMaxBytes; the counters add up; each result has its text.
#include <deque>
#include <string>

#include "fuzz_support.h"
#include "plexus/canopen/sdo_client.h"

namespace {

namespace can = plexus::can;
namespace canopen = plexus::canopen;
namespace cmd = plexus::canopen::sdo_command;
using plexus::fuzz::Broken;

constexpr canopen::NodeId kNode = 1;
constexpr plexus::TimeNs kMsNs = 1'000'000;
constexpr canopen::SdoClientOptions kOptions{
    .timeout = 10 * kMsNs, .retries = 1, .queue_capacity = 4};

class Harness {
 public:
  void Upload(std::uint16_t index, std::uint8_t subindex) {
    Track({canopen::SdoDirection::kUpload, index, subindex, {}, next_tag_},
          client_.Upload(index, subindex, next_tag_));
  }
  void Download(std::uint16_t index, std::uint8_t subindex, const canopen::SdoData& value) {
    Track({canopen::SdoDirection::kDownload, index, subindex, value, next_tag_},
          client_.Download(index, subindex, value, next_tag_));
  }
  void Respond(const can::Frame& frame) {
    if (!client_.Handle(frame, now_)) Broken("a frame on 0x581 not taken as the node's response");
    Drain();
  }
  void Wait(plexus::TimeNs duration) {
    now_ += duration;
    Drain();
  }
  // Time runs on until the last transfer is finished: each one takes at most every attempt's
  // timeout.
  void Finish() {
    for (std::size_t step = 0; step < (kOptions.queue_capacity + 1) * (kOptions.retries + 2) + 1;
         ++step) {
      Wait(kOptions.timeout);
    }
    if (client_.busy() || client_.queued() != 0) Broken("a transfer that never finishes");
    if (!pending_.empty()) Broken("an accepted request without a result");
    const canopen::SdoClientCounters& counters = client_.counters();
    if (counters.rejected != rejected_) Broken("refused requests not counted");
    if (counters.transfers != results_ || counters.done != done_ ||
        counters.aborted_by_server != aborted_) {
      Broken("the counters do not add up to the results");
    }
    if (aborts_sent_ != counters.timeouts + protocol_errors_) {
      Broken(std::to_string(aborts_sent_) + " aborts sent for " +
             std::to_string(counters.timeouts) + " timeouts and " +
             std::to_string(protocol_errors_) + " malformed responses");
    }
  }

 private:
  void Track(const canopen::SdoRequest& request, bool accepted) {
    ++next_tag_;
    if (accepted) {
      pending_.push_back(request);
    } else {
      ++rejected_;
    }
    Drain();
  }

  void Drain() {
    while (std::optional<can::Frame> frame = client_.NextFrame(now_)) {
      if (frame->extended || frame->remote || frame->error || frame->dlc != 8 ||
          frame->id != canopen::CobId(canopen::Service::kSdoRequest, kNode)) {
        Broken("the client sends a frame that is not 8 bytes on 0x601");
      }
      if (cmd::Specifier(frame->data[0]) == cmd::kAbort) ++aborts_sent_;
    }
    while (std::optional<canopen::SdoResult> result = client_.NextResult()) Check(*result);
  }

  void Check(const canopen::SdoResult& result) {
    if (pending_.empty()) Broken("a result without a request");
    const canopen::SdoRequest expected = pending_.front();
    pending_.pop_front();
    const canopen::SdoRequest& request = result.request;
    if (request.tag != expected.tag || request.direction != expected.direction ||
        request.index != expected.index || request.subindex != expected.subindex ||
        !std::ranges::equal(request.data.bytes(), expected.data.bytes())) {
      Broken("a result for another request than the oldest waiting");
    }
    if (result.attempts < 1 || result.attempts > kOptions.retries + 1) {
      Broken("a result after " + std::to_string(result.attempts) + " attempts");
    }
    ++results_;
    switch (result.outcome) {
      case canopen::SdoOutcome::kDone:
        ++done_;
        if (result.data.size() > canopen::kSdoMaxBytes) Broken("an upload beyond kSdoMaxBytes");
        break;
      case canopen::SdoOutcome::kAborted:
        ++aborted_;
        break;
      case canopen::SdoOutcome::kTimedOut:
        if (result.attempts != kOptions.retries + 1) Broken("a time-out before the last attempt");
        break;
      case canopen::SdoOutcome::kProtocolError:
        ++protocol_errors_;
        if (result.protocol_error == canopen::SdoProtocolError::kNone ||
            result.protocol_error == canopen::SdoProtocolError::kWrongObject ||
            result.protocol_error == canopen::SdoProtocolError::kUnexpected) {
          Broken("a transfer ended by a protocol error that is to be ignored");
        }
        break;
    }
    const std::string text = canopen::SdoResultText(kNode, result);
    if (!text.starts_with("node 1 SDO ")) Broken("a result's text: " + text);
  }

  canopen::SdoClient client_{kNode, kOptions};
  plexus::TimeNs now_ = 0;
  std::uint32_t next_tag_ = 0;
  std::deque<canopen::SdoRequest> pending_;
  std::uint64_t rejected_ = 0;
  std::uint64_t results_ = 0;
  std::uint64_t done_ = 0;
  std::uint64_t aborted_ = 0;
  std::uint64_t protocol_errors_ = 0;
  std::uint64_t aborts_sent_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Harness harness;
  std::size_t at = 0;
  const auto has = [&](std::size_t count) { return size - at >= count; };
  while (has(1)) {
    const std::uint8_t op = data[at++];
    switch (op & 3) {
      case 0:
        if (!has(3)) {
          at = size;
          break;
        }
        harness.Upload(static_cast<std::uint16_t>(data[at] | data[at + 1] << 8), data[at + 2]);
        at += 3;
        break;
      case 1: {
        if (!has(4)) {
          at = size;
          break;
        }
        const auto index = static_cast<std::uint16_t>(data[at] | data[at + 1] << 8);
        const std::uint8_t subindex = data[at + 2];
        const std::size_t length = std::min<std::size_t>(data[at + 3], size - at - 4);
        at += 4;
        harness.Download(index, subindex, canopen::SdoData::Bytes({data + at, length}));
        at += length;
        break;
      }
      case 2: {
        if (!has(8)) {
          at = size;
          break;
        }
        can::Frame frame;
        frame.id = canopen::CobId(canopen::Service::kSdoResponse, kNode);
        frame.dlc = std::min<std::uint8_t>(op >> 4, can::kMaxDataLength);
        std::copy_n(data + at, 8, frame.data.begin());
        at += 8;
        harness.Respond(frame);
        break;
      }
      case 3:
        if (!has(1)) {
          at = size;
          break;
        }
        harness.Wait(data[at++] * kMsNs);
        break;
    }
  }
  harness.Finish();
  return 0;
}
