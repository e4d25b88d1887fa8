// What `plexus test` prints and writes: one line per assertion, a summary per file, and JUnit
// XML for CI. Nothing here depends on the wall clock, so two lockstep runs print the same bytes.
#pragma once

#include <string>
#include <vector>

#include "testrun/runner.h"

namespace plexus::testrun {

// "PASS file:line: expect_value plant_output.value: value at 0.5 s is 0.39; expected 0.39 ± 0.01"
std::string FormatResult(const AssertionResult& result);
// "file: 3 assertions, 2 passed, 1 failed", or "file: error, not run: 2 problems"
std::string FormatSummary(const TestOutcome& outcome);

// JUnit XML: a <testsuite> per file, a <testcase> per assertion (<failure> when it failed); a file
// that could not run is one <testcase> with an <error> listing its problems.
std::string JUnitXml(const std::vector<TestOutcome>& outcomes);

}  // namespace plexus::testrun
