// The launcher with real child processes: /bin/sh programs that print, fail, crash, ignore
// SIGINT, and say when they are ready and when they stop. Stop signals are real (SIGINT to this
// process, as a terminal's Ctrl-C reaches `plexus launch`), sent once the children said they
// are ready; nothing waits on a guessed time.
#include "launch/launcher.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "support/files.h"

namespace plexus::launch {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::LinesOf;

struct Outcome {
  int code = -1;
  std::vector<std::string> lines;   // the processes' output, prefixed
  std::vector<std::string> events;  // the launcher's own lines
};

LaunchPlan Shell(const std::string& name, const std::string& script,
                 RestartPolicy restart = RestartPolicy::kNever, int max_restarts = 0) {
  return {.name = name,
          .argv = {"/bin/sh", "-c", script},
          .restart = restart,
          .max_restarts = max_restarts,
          .restart_delay_ns = 0,
          .stop_timeout_ns = 10'000'000'000};
}

// A program that says "ready" (and, given a directory, makes a file NAME there), then runs until
// SIGINT, when it says "stopping NAME" and exits 0.
LaunchPlan Server(const std::string& name, const std::string& directory = "") {
  return Shell(name, "trap 'echo stopping " + name + "; exit 0' INT; echo ready; " +
                         (directory.empty() ? "" : "touch " + directory + "/" + name + "; ") +
                         "while :; do sleep 0.01; done");
}

std::string ReadAll(std::FILE* file) {
  std::rewind(file);
  std::string text;
  char buffer[4096];
  for (std::size_t count; (count = std::fread(buffer, 1, sizeof buffer, file)) > 0;) {
    text.append(buffer, count);
  }
  return text;
}

// Runs `plans`; once `ready` lines saying "ready" have come, sends this process SIGINT.
Outcome Launch(const std::vector<LaunchPlan>& plans, int ready = -1) {
  int ends[2];
  EXPECT_EQ(pipe(ends), 0);
  std::FILE* lines = fdopen(ends[1], "w");
  std::FILE* events = std::tmpfile();
  std::string text;
  std::thread reader([&] {
    int seen = 0;
    char buffer[4096];
    for (ssize_t count; (count = read(ends[0], buffer, sizeof buffer)) > 0;) {
      const std::size_t before = text.size();
      text.append(buffer, static_cast<std::size_t>(count));
      for (std::size_t at = before; (at = text.find("| ready\n", at)) != std::string::npos; ++at) {
        if (++seen == ready) kill(getpid(), SIGINT);
      }
    }
  });
  Outcome outcome;
  outcome.code = RunProcesses(plans, {.lines = lines, .events = events});
  std::fclose(lines);
  reader.join();
  close(ends[0]);
  outcome.lines = LinesOf(text);
  outcome.events = LinesOf(ReadAll(events));
  std::fclose(events);
  return outcome;
}

std::vector<std::string> Matching(const std::vector<std::string>& lines, const std::string& text) {
  std::vector<std::string> found;
  for (const std::string& line : lines) {
    if (line.find(text) != std::string::npos) found.push_back(line);
  }
  return found;
}

TEST(Launcher, PrefixesEveryLineWithTheAlignedProcessName) {
  const Outcome outcome =
      Launch({Shell("a", "printf 'one\\ntwo\\n'; printf 'to stderr\\n' >&2; printf 'no newline'"),
              Shell("long-name", "echo three")});
  EXPECT_EQ(outcome.code, 0);
  EXPECT_THAT(Matching(outcome.lines, "a         | "),
              ElementsAre("a         | one", "a         | two", "a         | to stderr",
                          "a         | no newline"));
  EXPECT_THAT(Matching(outcome.lines, "long-name | "), ElementsAre("long-name | three"));
  EXPECT_EQ(outcome.events.back(), "plexus launch: all 2 processes ended cleanly");
}

TEST(Launcher, RestartsOnFailureUpToItsLimitAndNamesTheProcessThatFailed) {
  const Outcome outcome = Launch({Shell("fine", "echo done"), Shell("flaky", "echo run; exit 3",
                                                                    RestartPolicy::kOnFailure, 2)});
  EXPECT_THAT(Matching(outcome.lines, "flaky | run"), ::testing::SizeIs(3));  // 1 + 2 restarts
  EXPECT_THAT(
      Matching(outcome.events, "restarting \"flaky\""),
      ElementsAre(HasSubstr("restart 1 of at most 2"), HasSubstr("restart 2 of at most 2")));
  EXPECT_EQ(outcome.code, kExitProcessFailedBase + 2);
  EXPECT_EQ(outcome.events.back(),
            "plexus launch: failed: process \"flaky\" (the 2nd in the system file) exited with "
            "code 3 after 2 restarts; exit code 12");
}

TEST(Launcher, OnFailureLeavesACleanExitAndAlwaysRestartsIt) {
  Outcome outcome = Launch({Shell("once", "echo run", RestartPolicy::kOnFailure, 5)});
  EXPECT_THAT(Matching(outcome.lines, "run"), ::testing::SizeIs(1));
  EXPECT_EQ(outcome.code, 0);
  outcome = Launch({Shell("again", "echo run", RestartPolicy::kAlways, 2)});
  EXPECT_THAT(Matching(outcome.lines, "run"), ::testing::SizeIs(3));
  EXPECT_EQ(outcome.code, 0);
}

TEST(Launcher, NeverRestartsAndAFailureStopsTheOthersInReverseOrder) {
  const testing::TemporaryDirectory ready;
  const Outcome outcome =
      Launch({Server("first", ready.str()), Server("second", ready.str()),
              Shell("broken", "until [ -e " + ready.str() + "/first ] && [ -e " + ready.str() +
                                  "/second ]; do sleep 0.01; done; exit 4")});
  EXPECT_EQ(outcome.code, kExitProcessFailedBase + 3);
  EXPECT_THAT(Matching(outcome.lines, "| stopping"),
              ElementsAre("second | stopping second", "first  | stopping first"));
  EXPECT_THAT(outcome.events.back(), HasSubstr("process \"broken\" (the 3rd in the system file) "
                                               "exited with code 4; exit code 13"));
}

TEST(Launcher, SigintStopsEveryProcessInReverseOrderAndExitsZero) {
  const Outcome outcome = Launch({Server("a"), Server("b"), Server("c")}, /*ready=*/3);
  EXPECT_EQ(outcome.code, 0);
  EXPECT_THAT(Matching(outcome.lines, "| stopping"),
              ElementsAre("c | stopping c", "b | stopping b", "a | stopping a"));
  EXPECT_THAT(Matching(outcome.events, "stopping \""),
              ElementsAre(HasSubstr("\"c\" (SIGINT)"), HasSubstr("\"b\" (SIGINT)"),
                          HasSubstr("\"a\" (SIGINT)")));
}

TEST(Launcher, AProcessThatIgnoresSigintIsKilledAfterItsStopTimeout) {
  LaunchPlan stubborn = Shell("stubborn", "trap '' INT; echo ready; while :; do sleep 0.01; done");
  stubborn.stop_timeout_ns = 200'000'000;
  const Outcome outcome = Launch({Server("polite"), stubborn}, /*ready=*/2);
  EXPECT_EQ(outcome.code, kExitProcessFailedBase + 2);
  EXPECT_THAT(Matching(outcome.lines, "| stopping"), ElementsAre("polite   | stopping polite"));
  EXPECT_THAT(outcome.events,
              ::testing::Contains("plexus launch: \"stubborn\" did not stop within its "
                                  "stop_timeout_ms (200 ms): SIGKILL"));
  EXPECT_EQ(outcome.events.back(),
            "plexus launch: failed: process \"stubborn\" (the 2nd in the system file) did not "
            "stop within stop_timeout_ms and was killed by signal 9 (Killed); exit code 12");
}

TEST(Launcher, ADeathBySignalIsNamed) {
  const Outcome outcome = Launch({Shell("crash", "kill -SEGV $$")});
  EXPECT_EQ(outcome.code, kExitProcessFailedBase + 1);
  EXPECT_EQ(outcome.events.back(),
            "plexus launch: failed: process \"crash\" (the 1st in the system file) was killed by "
            "signal 11 (Segmentation fault); exit code 11");
}

TEST(Launcher, AProgramThatCannotBeExecutedFails) {
  const Outcome outcome = Launch({{.name = "missing", .argv = {"/nonexistent/program"}}});
  EXPECT_EQ(outcome.code, kExitProcessFailedBase + 1);
  EXPECT_THAT(outcome.lines, ElementsAre("missing | exec failed: No such file or directory"));
  EXPECT_THAT(outcome.events.back(), HasSubstr("exited with code 127"));
}

}  // namespace
}  // namespace plexus::launch
