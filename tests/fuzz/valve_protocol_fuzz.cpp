// The hand's valve-terminal protocol, PTP v1 (plugins/hand/valve_terminal/valve_protocol.cpp), on
// arbitrary datagrams, as the host's session and the simulated terminal receive them. Byte 0:
// bit 0 chooses the receiver (0 host, 1 terminal); the rest is the datagram.
// Checked, as valve_protocol.h promises: a datagram decodes, and then encodes back to the same
// bytes, or is refused with a message naming its byte offset (inside the datagram or at its end)
// and its field; the receivers take it or say why, and neither crashes.
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "hand/valve_terminal/host_session.h"
#include "hand/valve_terminal/terminal_model.h"
#include "hand/valve_terminal/valve_protocol.h"

namespace {

namespace valve = plexus::hand::valve;
using plexus::fuzz::Broken;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return -1;
  const bool to_terminal = (data[0] & 1) != 0;
  const std::string_view datagram = plexus::fuzz::AsText(data + 1, size - 1);

  const valve::Decoded decoded = valve::Decode(datagram);
  if (decoded.ok) {
    if (valve::Encode(decoded.datagram) != datagram) {
      Broken("a datagram that decodes does not encode back to its bytes");
    }
  } else {
    const std::string prefix = "byte " + std::to_string(decoded.error.offset) + " (";
    if (!decoded.error.message.starts_with(prefix)) {
      Broken("a refusal that does not start with its offset and field: " + decoded.error.message);
    }
    if (decoded.error.offset > datagram.size()) Broken("a refusal past the datagram's end");
  }

  if (to_terminal) {
    valve::TerminalModel terminal({});
    const std::string why = terminal.Receive(datagram, 1000);
    if (!decoded.ok && why.empty()) Broken("the terminal took a malformed datagram");
    (void)terminal.Advance(200000000);  // past the watchdog: SAFE or never started
  } else {
    plexus::serial::LinkCounters link;
    link.Reset();
    valve::HostSession session({}, link);
    std::string error;
    const bool taken = session.Received(datagram, 1000, error).has_value();
    if (taken == !error.empty()) Broken("the host both took a datagram and refused it, or neither");
    if (taken && !std::holds_alternative<valve::State>(decoded.datagram.message)) {
      Broken("the host took something other than a STATE");
    }
  }
  return 0;
}
