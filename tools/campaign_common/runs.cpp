#include "runs.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "graph/graph_xml.h"

namespace plexus::campaign {

void ForEachInParallel(std::size_t count, int jobs, const std::string& stage,
                       const Progress& progress, const std::function<void(std::size_t)>& work) {
  std::atomic<std::size_t> next{0};
  std::mutex mutex;  // guards done, failure and the progress callback
  std::size_t done = 0;
  std::exception_ptr failure;
  const auto worker = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        work(i);
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        next = count;
        return;
      }
      const std::lock_guard lock(mutex);
      ++done;
      if (progress) progress(stage, done, count);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::max(1, jobs); ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& thread : threads) thread.join();
  if (failure) std::rethrow_exception(failure);
}

void PrintProgress(const char* tool, const std::string& stage, std::size_t done,
                   std::size_t total) {
  if (done * 10 / total != (done - 1) * 10 / total || done == total) {
    std::fprintf(stderr, "%s: %s %zu/%zu\n", tool, stage.c_str(), done, total);
  }
}

Progress ProgressOnStderr(const char* tool) {
  return [tool](const std::string& stage, std::size_t done, std::size_t total) {
    PrintProgress(tool, stage, done, total);
  };
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string DescribeErrors(const std::vector<testrun::Diagnostic>& errors) {
  std::string text;
  for (const auto& error : errors) text += "\n  " + error.ToString();
  return text;
}

std::string GraphParameter(const std::string& graph_file, const std::string& component,
                           const std::string& parameter) {
  const graph::LoadedGraph loaded = graph::LoadGraphFile(graph_file);
  if (!loaded.errors.empty()) {
    throw std::runtime_error("cannot load " + graph_file + DescribeErrors(loaded.errors));
  }
  for (const graph::ComponentSpec& spec : loaded.graph.components) {
    if (spec.name != component) continue;
    for (auto setting = spec.parameters.rbegin(); setting != spec.parameters.rend(); ++setting) {
      if (setting->name == parameter) return setting->value;
    }
  }
  throw std::runtime_error(graph_file + " sets no " + component + "." + parameter);
}

void WriteFile(const std::string& directory, const std::string& file, const std::string& text) {
  const std::string path = (std::filesystem::path(directory) / file).string();
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace plexus::campaign
