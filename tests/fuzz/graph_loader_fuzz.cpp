// The graph loader (core/src/graph/graph_xml.cpp, xml_reader.cpp) on arbitrary text: every input
// must load to a graph and diagnostics, never crash, hang or grow without bound. The file name
// places the text beside the graph loader's test fixtures, so that <include>s of them
// ("fragments/plant.xml", "closed_loop.xml") are followed into real files.
#include "fuzz_support.h"
#include "graph/graph_xml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string kFileName =
      std::string(PLEXUS_SOURCE_DIR) + "/tests/core/graph/fixtures/fuzz_input.xml";
  const std::string text(plexus::fuzz::AsText(data, size));
  plexus::graph::LoadedGraph loaded = plexus::graph::LoadGraphText(text, kFileName);
  for (const plexus::graph::Diagnostic& error : loaded.errors) {
    if (error.message.empty()) plexus::fuzz::Broken("a diagnostic without a message");
  }
  // Overrides go through the same parameter lists the loader filled.
  plexus::graph::ApplyOverrides({"plant.gain=2", "controller.kp=0.5", "x=1"}, loaded);
  return 0;
}
