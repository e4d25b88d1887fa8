// The cannelloni v2 datagram decoder (core/src/can/cannelloni_bus.cpp, DatagramReader) on
// arbitrary datagrams, and the sequence check on their seq_no. Checked, as cannelloni_bus.h
// promises: a header is refused exactly when it is short or not version 2 DATA; the reader ends
// (kEnd or kMalformed) within the frames its header counts, and stays ended; every frame is
// valid; an error names a byte inside the datagram, the frame it was reading and a field, and
// formats as "byte N (...)"; the frames read encode (DatagramWriter) into a datagram that reads
// back to them; the sequence check never counts more than 127 lost datagrams at once.
#include <cstdio>
#include <string>
#include <vector>

#include "can/cannelloni_bus.h"
#include "fuzz_support.h"

namespace {

namespace can = plexus::can;
namespace cannelloni = plexus::can::cannelloni;
using plexus::fuzz::Broken;
using Item = cannelloni::DatagramReader::Item;

struct Decoded {
  std::vector<can::Frame> frames;
  std::size_t fd_frames = 0;
  Item end = Item::kEnd;
};

Decoded Decode(std::span<const std::uint8_t> bytes) {
  cannelloni::DatagramReader reader(bytes);
  Decoded decoded;
  // Each item but the last takes a counted frame.
  for (std::size_t items = 0;; ++items) {
    if (items > reader.count()) Broken("the reader gives more items than the header counts");
    can::Frame frame;
    const Item item = reader.Next(frame);
    if (item == Item::kFrame) {
      if (!frame.Valid()) Broken("the reader gives an invalid frame");
      decoded.frames.push_back(frame);
    } else if (item == Item::kFdFrame) {
      ++decoded.fd_frames;
    } else {
      decoded.end = item;
      can::Frame after;
      if (reader.Next(after) != item) Broken("the reader does not stay ended");
      break;
    }
  }
  return decoded;
}

void CheckError(std::span<const std::uint8_t> bytes) {
  cannelloni::DatagramReader reader(bytes);
  can::Frame frame;
  std::uint16_t index = 0;
  Item item;
  while ((item = reader.Next(frame)) == Item::kFrame || item == Item::kFdFrame) ++index;
  if (item != Item::kMalformed) return;
  const cannelloni::DecodeError& error = reader.error();
  if (error.offset > bytes.size()) Broken("an error at a byte past the datagram's end");
  const bool frame_field =
      error.field == cannelloni::Field::kCanId || error.field == cannelloni::Field::kLength ||
      error.field == cannelloni::Field::kFdFlags || error.field == cannelloni::Field::kData;
  if (frame_field && error.frame != index) Broken("an error that names another frame");
  if (frame_field && reader.remaining() == 0) Broken("a frame error with no frame remaining");
  if (error.problem == nullptr || error.problem[0] == '\0') Broken("an error without a problem");
  char text[256];
  const std::string message = cannelloni::FormatDecodeError(error, reader.count(), text);
  if (!message.starts_with("byte " + std::to_string(error.offset) + " (")) {
    Broken("an error that does not start with its byte: " + message);
  }
  if (message != cannelloni::DescribeDecodeError(error, reader.count())) {
    Broken("FormatDecodeError and DescribeDecodeError differ: " + message);
  }
}

void CheckHeader(std::span<const std::uint8_t> bytes) {
  const bool valid = bytes.size() >= cannelloni::kHeaderBytes && bytes[0] == cannelloni::kVersion &&
                     bytes[1] == cannelloni::kOpData;
  const cannelloni::DatagramReader reader(bytes);
  if (reader.header_valid() != valid) Broken("the header check disagrees with the format");
  if (valid && (reader.sequence() != bytes[2] || reader.count() != (bytes[3] << 8 | bytes[4]))) {
    Broken("the header's seq_no or count is read wrong");
  }
}

void CheckReencoding(const Decoded& decoded) {
  std::vector<std::uint8_t> buffer(cannelloni::kMaxDatagramBytes);
  cannelloni::DatagramWriter writer(buffer);
  for (const can::Frame& frame : decoded.frames) {
    if (!writer.Append(frame)) Broken("the frames of one datagram do not fit in one");
  }
  const std::span<const std::uint8_t> again = writer.Finish(7);
  const Decoded back = Decode(again);
  if (back.end != Item::kEnd || back.fd_frames != 0 || back.frames != decoded.frames) {
    Broken("the frames read encode into a datagram that reads back differently");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  CheckHeader(bytes);
  const Decoded decoded = Decode(bytes);
  CheckError(bytes);
  CheckReencoding(decoded);

  // The bytes as a run of seq_no values, as the tunnel sees them.
  cannelloni::SequenceTracker tracker;
  for (std::uint8_t sequence : bytes) {
    const cannelloni::SequenceTracker::Check check = tracker.Observe(sequence);
    if (check.lost > 127 || (check.resynchronised && check.lost != 0)) {
      Broken("the sequence check counts " + std::to_string(check.lost) + " lost datagrams");
    }
  }
  return 0;
}
