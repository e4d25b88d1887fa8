// Reading test files (format: docs/testing.md) into a TestSpec, with the graph loader's file:line
// diagnostics: malformed XML, unknown elements and attributes (with the valid ones and a "did you
// mean"), missing attributes, numbers that do not parse or are out of range, times after the end
// of the run, CSV files that cannot be read. A file without any assertion is an error.
#pragma once

#include <string>
#include <vector>

#include "testrun/test_spec.h"

namespace plexus::testrun {

struct LoadedTest {
  TestSpec test;
  // Every problem found; the test cannot run unless this is empty.
  std::vector<Diagnostic> errors;
};

LoadedTest LoadTestFile(const std::string& path);
// The same for text in memory; `file_name` is used in diagnostics and to resolve relative paths.
LoadedTest LoadTestText(const std::string& text, const std::string& file_name);

}  // namespace plexus::testrun
