// The test-file loader (core/src/testrun/test_file.cpp) on arbitrary text: every input must load
// to a test and diagnostics, never crash, hang or grow without bound. The file name places the
// text beside the loader's test fixtures, so that graph="loop.xml" and the fixtures' CSV files
// are read as a real test file would read them.
#include "fuzz_support.h"
#include "testrun/test_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string kFileName =
      std::string(PLEXUS_SOURCE_DIR) + "/tests/testrun/fixtures/fuzz_input.test.xml";
  const std::string text(plexus::fuzz::AsText(data, size));
  const plexus::testrun::LoadedTest loaded = plexus::testrun::LoadTestText(text, kFileName);
  for (const plexus::testrun::Diagnostic& error : loaded.errors) {
    if (error.message.empty()) plexus::fuzz::Broken("a diagnostic without a message");
  }
  return 0;
}
