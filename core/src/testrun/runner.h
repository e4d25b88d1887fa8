// Running one test: its graph loaded as `plexus run` loads it, the test's overrides and removals
// applied, drivers, probes and state monitors added (instruments.h), the whole checked by the
// graph check, run through the host in lockstep time (or on the wall clock), and every assertion
// evaluated over what the probes recorded (assertions.h). In-process only: no DDS. The test's
// helper programs (launch.h) run around the graph, with {tmp} its own temporary directory.
#pragma once

#include <string>
#include <vector>

#include "runtime/executor.h"
#include "runtime/plugin_loader.h"
#include "testrun/assertions.h"
#include "testrun/test_spec.h"

namespace plexus::testrun {

struct RunSettings {
  internal::ClockMode mode = internal::ClockMode::kSimulated;
  // "component.param=value", applied after the test file's <set>s (plexus test --set).
  std::vector<std::string> overrides;
  std::string output_directory = ".";
  // Where <launch> looks up a program given by a bare name; empty: next to this executable.
  std::string program_directory;
};

struct TestOutcome {
  std::string file;
  std::string name;
  // Why the test could not run, or its run failed to start: the test is an error, not a pass.
  std::vector<Diagnostic> errors;
  std::vector<AssertionResult> results;  // in file order
  bool passed() const;
};

TestOutcome RunTestFile(const std::string& path, const internal::PluginCatalog& plugins,
                        const RunSettings& settings);
TestOutcome RunTest(const TestSpec& test, const internal::PluginCatalog& plugins,
                    const RunSettings& settings);

}  // namespace plexus::testrun
