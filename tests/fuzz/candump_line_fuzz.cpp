// candump logs (core/src/can/candump_format.cpp, candump_bus.cpp) on arbitrary text: each line
// through ParseCandumpLine, then the whole text as a file through ReadCandumpFile and the
// candump:FILE replay. Checked, as candump_format.h and candump_bus.h promise: a line's error
// starts "line N, column C: " with C inside the line (or just after it); a parsed line is a
// valid frame that formats back to a line parsing to the same frame, interface, direction and
// microsecond; its frame's cansend text parses back to it; the file reader fails exactly when a
// line does, naming the file and the first bad line; a replay gives every frame of the file, in
// order, unless a timestamp goes back before the first, which it refuses.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "can/candump_bus.h"
#include "can/candump_format.h"
#include "fuzz_support.h"

namespace {

namespace can = plexus::can;
using plexus::fuzz::Broken;

// A file the replay reads, in a folder of its own made once per process: in memory where
// /dev/shm exists, since every input is written to it.
const std::string& LogPath() {
  static const std::string path = [] {
    std::string folder = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    folder += "/plexus_candump_fuzz_XXXXXX";
    if (mkdtemp(folder.data()) == nullptr) Broken("cannot make a temporary folder");
    static std::string made = folder;
    std::atexit([] {
      std::remove((made + "/input.log").c_str());
      rmdir(made.c_str());
    });
    return made + "/input.log";
  }();
  return path;
}

std::string LineText(std::size_t number, std::string_view line) {
  return "line " + std::to_string(number) + " \"" + std::string(line) + "\"";
}

void CheckError(std::size_t number, std::string_view line, const std::string& message) {
  const std::string prefix = "line " + std::to_string(number) + ", column ";
  if (!message.starts_with(prefix)) Broken(LineText(number, line) + ": error " + message);
  const std::size_t column = std::strtoull(message.c_str() + prefix.size(), nullptr, 10);
  if (column < 1 || column > line.size() + 1) {
    Broken(LineText(number, line) + ": error names a column outside the line: " + message);
  }
}

void CheckParsed(std::size_t number, std::string_view line, const can::CandumpLine& parsed) {
  if (!parsed.frame.Valid()) Broken(LineText(number, line) + " parses to an invalid frame");
  if (parsed.timestamp_ns < 0 || parsed.frame.timestamp_ns != parsed.timestamp_ns) {
    Broken(LineText(number, line) + " parses to a bad timestamp");
  }
  const std::string text = FormatCandumpLine(parsed);
  plexus::Result<can::CandumpLine> again = can::ParseCandumpLine(text, number);
  if (!again.ok()) {
    Broken(LineText(number, line) + " formats as \"" + text +
           "\", which fails: " + again.message());
  }
  if (!(again->frame == parsed.frame) || again->interface != parsed.interface ||
      again->direction != parsed.direction ||
      again->timestamp_ns != parsed.timestamp_ns / 1000 * 1000) {
    Broken(LineText(number, line) + " formats as \"" + text + "\", which parses differently");
  }
  const std::string cansend = can::FormatCansendFrame(parsed.frame);
  plexus::Result<can::Frame> frame = can::ParseCansendFrame(cansend);
  if (!frame.ok() || !(*frame == parsed.frame)) {
    Broken(LineText(number, line) + ": its frame's cansend text \"" + cansend +
           "\" does not parse back to it");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = plexus::fuzz::AsText(data, size);

  // What ReadCandumpFile should make of the text, line by line as std::getline splits it.
  std::vector<can::Frame> frames;
  std::size_t first_bad = 0;
  std::size_t number = 1;
  for (std::size_t at = 0; at < text.size(); ++number) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    std::string_view line = text.substr(at, end - at);
    at = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line[0] == '#') continue;
    plexus::Result<can::CandumpLine> parsed = can::ParseCandumpLine(line, number);
    if (parsed.ok()) {
      CheckParsed(number, line, *parsed);
      frames.push_back(parsed->frame);
    } else {
      CheckError(number, line, parsed.message());
      if (first_bad == 0) first_bad = number;
    }
  }

  const std::string& path = LogPath();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) Broken("cannot write " + path);
  }
  plexus::Result<std::vector<can::CandumpLine>> read = can::ReadCandumpFile(path);
  if (first_bad != 0) {
    const std::string expected = path + ": line " + std::to_string(first_bad) + ", ";
    if (read.ok())
      Broken("ReadCandumpFile reads a file whose line " + std::to_string(first_bad) +
             " does not parse");
    if (!read.message().starts_with(expected)) {
      Broken("ReadCandumpFile's error does not name the file and line " +
             std::to_string(first_bad) + ": " + read.message());
    }
    return 0;
  }
  if (!read.ok()) Broken("ReadCandumpFile fails on lines that parse: " + read.message());
  if (read->size() != frames.size()) Broken("ReadCandumpFile reads another number of lines");

  plexus::Result<can::BusUrl> url = can::BusUrl::Parse("candump:" + path);
  if (!url.ok()) Broken("the replay URL does not parse: " + url.message());
  plexus::Result<std::unique_ptr<can::CandumpBus>> bus = can::CandumpBus::Open(*url, {});
  const bool goes_back = std::any_of(frames.begin(), frames.end(), [&](const can::Frame& frame) {
    return frame.timestamp_ns < frames.front().timestamp_ns;
  });
  if (goes_back) {
    if (bus.ok()) Broken("the replay takes a log whose time goes back before its first line");
    return 0;
  }
  if (!bus.ok()) Broken("the replay refuses a log that reads: " + bus.message());
  if ((*bus)->remaining() != frames.size()) Broken("the replay holds another number of frames");
  plexus::TimeNs last = 0;
  for (const can::Frame& frame : frames) {
    last = std::max(last, frame.timestamp_ns - frames.front().timestamp_ns);
  }
  // The first Receive() sets the replay's origin, at 0; the rest may take everything up to the end.
  for (std::size_t i = 0; i < frames.size(); ++i) {
    std::optional<can::Frame> replayed = (*bus)->Receive(i == 0 ? 0 : last);
    if (!replayed || !(*replayed == frames[i])) {
      Broken("the replay gives another frame than the log's frame " + std::to_string(i));
    }
  }
  if ((*bus)->Receive(last)) Broken("the replay gives more frames than the log has");
  return 0;
}
