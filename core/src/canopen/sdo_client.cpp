#include "plexus/canopen/sdo_client.h"

#include <algorithm>
#include <string>

#include "text.h"

namespace plexus::canopen {

namespace cmd = sdo_command;

std::string_view SdoProtocolErrorName(SdoProtocolError error) {
  switch (error) {
    case SdoProtocolError::kNone:
      return "none";
    case SdoProtocolError::kWrongDlc:
      return "wrong DLC (SDO frames have 8 bytes)";
    case SdoProtocolError::kBadCommandSpecifier:
      return "bad command specifier";
    case SdoProtocolError::kToggleMismatch:
      return "toggle bit not alternated";
    case SdoProtocolError::kCutShort:
      return "segmented transfer cut short";
    case SdoProtocolError::kTooLong:
      return "more data than announced or than fits";
    case SdoProtocolError::kWrongObject:
      return "response for another object";
    case SdoProtocolError::kUnexpected:
      return "response with no transfer in flight";
  }
  return "unknown";
}

std::string SdoResultText(NodeId node, const SdoResult& result) {
  const SdoRequest& request = result.request;
  std::string text = "node " + std::to_string(node) + " SDO " +
                     (request.direction == SdoDirection::kUpload ? "upload " : "download ") +
                     internal::ObjectText(request.index, request.subindex) + ": ";
  switch (result.outcome) {
    case SdoOutcome::kDone:
      return text + "done, " +
             std::to_string(request.direction == SdoDirection::kUpload ? result.data.size()
                                                                       : request.data.size()) +
             " bytes";
    case SdoOutcome::kAborted:
      return text + "aborted by the server with " + SdoAbortDescription(result.abort_code);
    case SdoOutcome::kTimedOut:
      return text + "timed out: no response in " + std::to_string(result.attempts) +
             (result.attempts == 1 ? " attempt" : " attempts");
    case SdoOutcome::kProtocolError:
      return text +
             "malformed response: " + std::string(SdoProtocolErrorName(result.protocol_error)) +
             "; aborted with " + SdoAbortDescription(result.abort_code);
  }
  return text;
}

SdoClient::SdoClient(NodeId node, SdoClientOptions options)
    : node_(node),
      options_(options),
      request_id_(CobId(Service::kSdoRequest, node)),
      response_id_(CobId(Service::kSdoResponse, node)),
      requests_(std::max<std::size_t>(options.queue_capacity, 1)),
      results_(std::max<std::size_t>(options.queue_capacity, 1) + 1),
      outbox_(2) {}

bool SdoClient::Enqueue(const SdoRequest& request) {
  if (requests_.Push(request)) return true;
  ++counters_.rejected;
  return false;
}

bool SdoClient::Upload(std::uint16_t index, std::uint8_t subindex, std::uint32_t tag) {
  SdoRequest request;
  request.direction = SdoDirection::kUpload;
  request.index = index;
  request.subindex = subindex;
  request.tag = tag;
  return Enqueue(request);
}

bool SdoClient::Download(std::uint16_t index, std::uint8_t subindex, const SdoData& data,
                         std::uint32_t tag) {
  SdoRequest request;
  request.direction = SdoDirection::kDownload;
  request.index = index;
  request.subindex = subindex;
  request.data = data;
  request.tag = tag;
  return Enqueue(request);
}

void SdoClient::Send(const can::Frame& frame, TimeNs now) {
  outbox_.Push(frame);
  active_->deadline = now + options_.timeout;
}

void SdoClient::StartAttempt(TimeNs now) {
  Transfer& transfer = *active_;
  const SdoRequest& request = transfer.result.request;
  ++transfer.result.attempts;
  transfer.phase = Phase::kInitiate;
  transfer.toggle = false;
  transfer.offset = 0;
  transfer.announced.reset();
  transfer.last_sent = false;
  transfer.result.data.Clear();
  if (request.direction == SdoDirection::kUpload) {
    Send(EncodeSdoFrame(request_id_, cmd::kInitiateUpload << 5, request.index, request.subindex, 0),
         now);
    return;
  }
  const std::size_t size = request.data.size();
  if (size >= 1 && size <= kSdoExpeditedBytes) {
    // Expedited, size indicated: n = bytes of the 4 that carry no data.
    const auto unused = static_cast<std::uint8_t>((kSdoExpeditedBytes - size) << 2);
    Send(EncodeSdoFrame(request_id_,
                        cmd::kInitiateDownload << 5 | unused | cmd::kExpeditedBit | cmd::kSizeBit,
                        request.index, request.subindex,
                        static_cast<std::uint32_t>(request.data.AsUnsigned())),
         now);
    return;
  }
  Send(EncodeSdoFrame(request_id_, cmd::kInitiateDownload << 5 | cmd::kSizeBit, request.index,
                      request.subindex, static_cast<std::uint32_t>(size)),
       now);
}

void SdoClient::SendNextDownloadSegment(TimeNs now) {
  Transfer& transfer = *active_;
  const std::span<const std::uint8_t> bytes = transfer.result.request.data.bytes();
  const std::size_t count = std::min(kSdoSegmentBytes, bytes.size() - transfer.offset);
  transfer.last_sent = transfer.offset + count == bytes.size();
  can::Frame frame;
  frame.id = request_id_;
  frame.dlc = 8;
  frame.data[0] = static_cast<std::uint8_t>(
      cmd::kDownloadSegment << 5 | (transfer.toggle ? cmd::kToggleBit : 0) |
      (kSdoSegmentBytes - count) << 1 | (transfer.last_sent ? cmd::kLastSegmentBit : 0));
  std::copy_n(bytes.begin() + transfer.offset, count, frame.data.begin() + 1);
  transfer.offset += count;
  Send(frame, now);
}

void SdoClient::Finish(SdoOutcome outcome) {
  SdoResult& result = active_->result;
  result.outcome = outcome;
  ++counters_.transfers;
  if (outcome == SdoOutcome::kDone) ++counters_.done;
  if (outcome == SdoOutcome::kAborted) ++counters_.aborted_by_server;
  results_.Push(result);  // room was checked before the transfer started
  active_.reset();
}

void SdoClient::Fail(SdoProtocolError error, std::uint32_t abort_code) {
  ++counters_.protocol_errors[static_cast<std::size_t>(error)];
  if (error == SdoProtocolError::kWrongObject || error == SdoProtocolError::kUnexpected) return;
  const SdoRequest& request = active_->result.request;
  outbox_.Push(EncodeSdoAbort(request_id_, request.index, request.subindex, abort_code));
  active_->result.protocol_error = error;
  active_->result.abort_code = abort_code;
  Finish(SdoOutcome::kProtocolError);
}

bool SdoClient::Handle(const can::Frame& frame, TimeNs now) {
  if (frame.extended || frame.remote || frame.error || frame.id != response_id_) return false;
  if (!active_) {
    Fail(SdoProtocolError::kUnexpected, 0);
    return true;
  }
  if (frame.dlc != 8) {
    Fail(SdoProtocolError::kWrongDlc, sdo_abort::kGeneralError);
    return true;
  }
  const std::uint8_t specifier = cmd::Specifier(frame.data[0]);
  if (specifier == cmd::kAbort) {
    const SdoRequest& request = active_->result.request;
    if (SdoIndex(frame) != request.index || SdoSubindex(frame) != request.subindex) {
      Fail(SdoProtocolError::kWrongObject, 0);
      return true;
    }
    active_->result.abort_code = SdoPayload(frame);
    Finish(SdoOutcome::kAborted);
    return true;
  }
  if (active_->phase == Phase::kInitiate) {
    HandleInitiateResponse(frame, now);
  } else {
    HandleSegmentResponse(frame, now);
  }
  return true;
}

void SdoClient::HandleInitiateResponse(const can::Frame& frame, TimeNs now) {
  Transfer& transfer = *active_;
  const SdoRequest& request = transfer.result.request;
  const std::uint8_t byte0 = frame.data[0];
  const bool upload = request.direction == SdoDirection::kUpload;
  if (cmd::Specifier(byte0) !=
      (upload ? cmd::kInitiateUploadResponse : cmd::kInitiateDownloadResponse)) {
    Fail(SdoProtocolError::kBadCommandSpecifier, sdo_abort::kInvalidCommandSpecifier);
    return;
  }
  if (SdoIndex(frame) != request.index || SdoSubindex(frame) != request.subindex) {
    Fail(SdoProtocolError::kWrongObject, 0);
    return;
  }
  if (!upload) {
    if (request.data.size() >= 1 && request.data.size() <= kSdoExpeditedBytes) {
      Finish(SdoOutcome::kDone);
      return;
    }
    transfer.phase = Phase::kSegment;
    SendNextDownloadSegment(now);
    return;
  }
  if (byte0 & cmd::kExpeditedBit) {
    // With the size bit, n counts the bytes of 4 that carry no data; without it, all 4 count.
    const std::size_t size =
        byte0 & cmd::kSizeBit ? kSdoExpeditedBytes - (byte0 >> 2 & 0x3) : kSdoExpeditedBytes;
    transfer.result.data.Assign({frame.data.begin() + 4, size});
    Finish(SdoOutcome::kDone);
    return;
  }
  if (byte0 & cmd::kSizeBit) {
    const std::uint32_t size = SdoPayload(frame);
    if (size > kSdoMaxBytes) {
      Fail(SdoProtocolError::kTooLong, sdo_abort::kOutOfMemory);
      return;
    }
    transfer.announced = size;
  }
  transfer.phase = Phase::kSegment;
  Send(EncodeSdoFrame(request_id_, cmd::kUploadSegment << 5, 0, 0, 0), now);
}

void SdoClient::HandleSegmentResponse(const can::Frame& frame, TimeNs now) {
  Transfer& transfer = *active_;
  const std::uint8_t byte0 = frame.data[0];
  const bool upload = transfer.result.request.direction == SdoDirection::kUpload;
  if (cmd::Specifier(byte0) !=
      (upload ? cmd::kUploadSegmentResponse : cmd::kDownloadSegmentResponse)) {
    Fail(SdoProtocolError::kBadCommandSpecifier, sdo_abort::kInvalidCommandSpecifier);
    return;
  }
  if (((byte0 & cmd::kToggleBit) != 0) != transfer.toggle) {
    Fail(SdoProtocolError::kToggleMismatch, sdo_abort::kToggleBitNotAlternated);
    return;
  }
  transfer.toggle = !transfer.toggle;
  if (!upload) {
    if (transfer.last_sent) {
      Finish(SdoOutcome::kDone);
    } else {
      SendNextDownloadSegment(now);
    }
    return;
  }
  const std::size_t count = kSdoSegmentBytes - (byte0 >> 1 & 0x7);
  const bool last = byte0 & cmd::kLastSegmentBit;
  SdoData& data = transfer.result.data;
  if ((transfer.announced && data.size() + count > *transfer.announced) ||
      !data.Append({frame.data.begin() + 1, count})) {
    Fail(SdoProtocolError::kTooLong,
         transfer.announced ? sdo_abort::kLengthTooHigh : sdo_abort::kOutOfMemory);
    return;
  }
  if (!last) {
    Send(
        EncodeSdoFrame(request_id_,
                       cmd::kUploadSegment << 5 | (transfer.toggle ? cmd::kToggleBit : 0), 0, 0, 0),
        now);
    return;
  }
  if (transfer.announced && data.size() < *transfer.announced) {
    Fail(SdoProtocolError::kCutShort, sdo_abort::kLengthTooLow);
    return;
  }
  Finish(SdoOutcome::kDone);
}

std::optional<can::Frame> SdoClient::NextFrame(TimeNs now) {
  if (active_ && outbox_.size() == 0 && now >= active_->deadline) {
    ++counters_.timeouts;
    const SdoRequest& request = active_->result.request;
    outbox_.Push(
        EncodeSdoAbort(request_id_, request.index, request.subindex, sdo_abort::kTimedOut));
    if (active_->result.attempts <= options_.retries) {
      ++counters_.retries;
      StartAttempt(now);
    } else {
      active_->result.abort_code = sdo_abort::kTimedOut;
      Finish(SdoOutcome::kTimedOut);
    }
  }
  if (!active_ && outbox_.size() == 0 && !results_.full()) {
    if (std::optional<SdoRequest> request = requests_.Pop()) {
      // Not emplace(): clang 14 (the fuzz build) takes a nested struct with member initializers
      // as not default-constructible inside its enclosing class.
      active_ = Transfer{.result = {.request = *request}};
      StartAttempt(now);
    }
  }
  return outbox_.Pop();
}

std::optional<SdoResult> SdoClient::NextResult() { return results_.Pop(); }

}  // namespace plexus::canopen
