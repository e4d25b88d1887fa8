// What the experiment campaigns (tools/pneunet_campaign, tools/neck_campaign) share: many lockstep
// runs through the test runner (core/src/testrun/runner.h) on worker threads, with progress, and
// the small helpers around them. Each run is its own host without DDS; what hosts in one process
// share (the plugin catalog, the IDL registry, the log service) is safe from any thread
// (tools/pneunet_campaign/README.md, "Two workers in one process").
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "testrun/test_spec.h"

namespace plexus::campaign {

// Called after each finished run, one call at a time: the stage's name, done of total.
using Progress = std::function<void(const std::string& stage, std::size_t done, std::size_t total)>;

// Runs work(i) for every i in [0, count) on `jobs` threads (the caller's among them), each taking
// the next i from a shared counter, reporting each finished item; stops handing out work at the
// first failure and rethrows it once every thread has stopped.
void ForEachInParallel(std::size_t count, int jobs, const std::string& stage,
                       const Progress& progress, const std::function<void(std::size_t)>& work);

// Progress on stderr as "TOOL: STAGE DONE/TOTAL", one line per tenth of a stage and at its end:
// readable in a terminal and in a log file alike.
void PrintProgress(const char* tool, const std::string& stage, std::size_t done, std::size_t total);
// PrintProgress for `tool` (a string literal), as a campaign's Progress.
Progress ProgressOnStderr(const char* tool);

double SecondsSince(std::chrono::steady_clock::time_point start);

// The diagnostics of a run that could not run, one per indented line.
std::string DescribeErrors(const std::vector<testrun::Diagnostic>& errors);

// The value of `component.parameter` as the graph file (with its includes) writes it, its last
// setting; throws std::runtime_error naming the file when it sets none.
std::string GraphParameter(const std::string& graph_file, const std::string& component,
                           const std::string& parameter);

// Writes `text` to `directory`/`file`; throws std::runtime_error naming the path on failure.
void WriteFile(const std::string& directory, const std::string& file, const std::string& text);

}  // namespace plexus::campaign
