#include "testrun/report.h"

#include <tinyxml2.h>

#include <algorithm>

namespace plexus::testrun {

namespace {

std::size_t Failures(const TestOutcome& outcome) {
  return static_cast<std::size_t>(
      std::count_if(outcome.results.begin(), outcome.results.end(),
                    [](const AssertionResult& result) { return !result.passed; }));
}

std::string Problems(const TestOutcome& outcome) {
  std::string text;
  for (const Diagnostic& error : outcome.errors) text += error.ToString() + "\n";
  return text;
}

}  // namespace

std::string FormatResult(const AssertionResult& result) {
  return std::string(result.passed ? "PASS " : "FAIL ") + result.spec.where.ToString() + ": " +
         result.Describe();
}

std::string FormatSummary(const TestOutcome& outcome) {
  if (!outcome.errors.empty()) {
    const std::size_t count = outcome.errors.size();
    return outcome.file + ": error, not run: " + std::to_string(count) + " problem" +
           (count == 1 ? "" : "s");
  }
  const std::size_t failed = Failures(outcome);
  return outcome.file + ": " + std::to_string(outcome.results.size()) + " assertion" +
         (outcome.results.size() == 1 ? "" : "s") + ", " +
         std::to_string(outcome.results.size() - failed) + " passed, " + std::to_string(failed) +
         " failed";
}

std::string JUnitXml(const std::vector<TestOutcome>& outcomes) {
  std::size_t tests = 0;
  std::size_t failures = 0;
  std::size_t errors = 0;
  for (const TestOutcome& outcome : outcomes) {
    tests += outcome.errors.empty() ? outcome.results.size() : 1;
    failures += outcome.errors.empty() ? Failures(outcome) : 0;
    errors += outcome.errors.empty() ? 0 : 1;
  }
  tinyxml2::XMLPrinter printer;
  printer.PushHeader(false, true);
  printer.OpenElement("testsuites");
  printer.PushAttribute("name", "plexus test");
  printer.PushAttribute("tests", std::to_string(tests).c_str());
  printer.PushAttribute("failures", std::to_string(failures).c_str());
  printer.PushAttribute("errors", std::to_string(errors).c_str());
  for (const TestOutcome& outcome : outcomes) {
    printer.OpenElement("testsuite");
    printer.PushAttribute("name", outcome.name.c_str());
    printer.PushAttribute("file", outcome.file.c_str());
    printer.PushAttribute(
        "tests", std::to_string(outcome.errors.empty() ? outcome.results.size() : 1).c_str());
    printer.PushAttribute("failures",
                          std::to_string(outcome.errors.empty() ? Failures(outcome) : 0).c_str());
    printer.PushAttribute("errors", outcome.errors.empty() ? "0" : "1");
    if (!outcome.errors.empty()) {
      printer.OpenElement("testcase");
      printer.PushAttribute("name", "load and build");
      printer.PushAttribute("classname", outcome.name.c_str());
      printer.OpenElement("error");
      printer.PushAttribute("message", outcome.errors.front().ToString().c_str());
      printer.PushText(Problems(outcome).c_str());
      printer.CloseElement();
      printer.CloseElement();
    }
    for (const AssertionResult& result : outcome.results) {
      printer.OpenElement("testcase");
      const std::string name = "line " + std::to_string(result.spec.where.line) + ": " +
                               AssertionName(result.spec.kind) + " " + result.subject;
      printer.PushAttribute("name", name.c_str());
      printer.PushAttribute("classname", outcome.name.c_str());
      printer.PushAttribute("file", result.spec.where.file.c_str());
      printer.PushAttribute("line", result.spec.where.line);
      if (!result.passed) {
        printer.OpenElement("failure");
        printer.PushAttribute("message", result.Describe().c_str());
        printer.PushText(FormatResult(result).c_str());
        printer.CloseElement();
      }
      printer.OpenElement("system-out");
      printer.PushText(FormatResult(result).c_str());
      printer.CloseElement();
      printer.CloseElement();
    }
    printer.CloseElement();
  }
  printer.CloseElement();
  return printer.CStr();
}

}  // namespace plexus::testrun
