// LaunchedPrograms (<launch> helpers) with real processes. A test file's graph may run its whole
// duration before a helper has even started, so what must happen in a given order here is made to:
// each helper records its pid, and the test waits for the helper to end before stopping it. The
// run of a whole test file with helpers is in runner_test.cpp.
#include "testrun/launch.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "support/files.h"

namespace plexus::testrun {
namespace {

using ::testing::ElementsAre;
using Clock = std::chrono::steady_clock;

constexpr auto kPatience = std::chrono::seconds(20);  // for conditions that take milliseconds

bool WaitUntil(const std::function<bool()>& condition) {
  const auto deadline = Clock::now() + kPatience;
  while (!condition()) {
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// Whether our child `pid` has ended, leaving it unreaped for LaunchedPrograms, as it does.
bool HasEnded(pid_t pid) {
  siginfo_t info{};
  return waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
         info.si_pid == pid;
}

// Whether `pid` is gone or dead (a zombie that init has not reaped yet).
bool IsDead(pid_t pid) {
  if (kill(pid, 0) != 0) return errno == ESRCH;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string skip, state;
  // Fields: pid (comm) state; the commands here (sh, sleep) have no spaces in their name.
  return stat >> skip >> skip >> state && state == "Z";
}

class LaunchTest : public ::testing::Test {
 protected:
  // A /bin/sh helper running `script`, at line 3 of t.test.xml.
  LaunchSpec Shell(const std::string& script, const std::string& ready = "") {
    return {.name = "sh",
            .program = "/bin/sh",
            .args = {"-c", script},
            .ready = ready,
            .where = {.file = "t.test.xml", .line = 3}};
  }

  // A script's part that writes `words` (expanded by the shell) to the file `name`, atomically
  // (written aside, then renamed), once the helper has done what comes before it.
  std::string Writes(const std::string& name, const std::string& words) {
    const std::string path = directory_ / name;
    return "echo " + words + " > " + path + ".new; mv " + path + ".new " + path;
  }

  // What was written to `name`, once it is there; empty when it never comes.
  std::string Written(const std::string& name) {
    const std::string path = directory_ / name;
    if (!WaitUntil([&] { return std::filesystem::exists(path); })) return "";
    return plexus::testing::ReadFile(path);
  }

  // The pid a helper wrote to `name` (with Writes(name, "$$")), or 0.
  pid_t WrittenPid(const std::string& name) { return std::atoi(Written(name).c_str()); }

  static std::vector<std::string> Texts(const std::vector<Diagnostic>& errors) {
    std::vector<std::string> texts;
    for (const Diagnostic& error : errors) texts.push_back(error.ToString());
    return texts;
  }

  plexus::testing::TemporaryDirectory directory_;
  LaunchedPrograms programs_{directory_.str(), directory_.str()};
  std::vector<Diagnostic> errors_;
};

TEST_F(LaunchTest, WhatAHelperStartedGoesWithItEvenWhenTheHelperEndedFirst) {
  // The helper starts a background sleep, records both pids and exits at once, successfully.
  ASSERT_TRUE(programs_.Start(Shell("sleep 60 & " + Writes("pids", "$! $$")), errors_));
  std::istringstream pids(Written("pids"));
  pid_t background = 0, helper = 0;
  ASSERT_TRUE(pids >> background >> helper);
  ASSERT_TRUE(WaitUntil([&] { return HasEnded(helper); }));
  ASSERT_FALSE(IsDead(background));

  programs_.StopAll(errors_);
  EXPECT_THAT(Texts(errors_), ElementsAre());  // ending with 0 is no failure
  EXPECT_EQ(kill(helper, 0), -1) << "the helper was not reaped";
  // Killed with the helper's group; reaped by init, which may take a moment.
  EXPECT_TRUE(WaitUntil([&] { return IsDead(background); }))
      << "the helper's background sleep outlived the test";
}

TEST_F(LaunchTest, AHelperThatFailsBeforeItIsStoppedIsAnErrorWithWhatItPrinted) {
  ASSERT_TRUE(programs_.Start(Shell("echo gone; " + Writes("pid", "$$") + "; exit 4"), errors_));
  const pid_t helper = WrittenPid("pid");
  ASSERT_GT(helper, 0);
  ASSERT_TRUE(WaitUntil([&] { return HasEnded(helper); }));
  programs_.StopAll(errors_);
  EXPECT_THAT(
      Texts(errors_),
      ElementsAre("t.test.xml:3: error: <launch name=\"sh\">: /bin/sh exited with code 4 during "
                  "the test; it printed:\ngone\n"));
}

TEST_F(LaunchTest, AHelperKilledByASignalOfItsOwnIsAnError) {
  ASSERT_TRUE(programs_.Start(Shell(Writes("pid", "$$") + "; kill -KILL $$"), errors_));
  const pid_t helper = WrittenPid("pid");
  ASSERT_GT(helper, 0);
  ASSERT_TRUE(WaitUntil([&] { return HasEnded(helper); }));
  programs_.StopAll(errors_);
  EXPECT_THAT(
      Texts(errors_),
      ElementsAre("t.test.xml:3: error: <launch name=\"sh\">: /bin/sh was killed by signal 9 "
                  "(Killed) during the test; it printed nothing"));
}

TEST_F(LaunchTest, AHelperStillRunningIsStoppedWithoutAnError) {
  ASSERT_TRUE(programs_.Start(Shell(Writes("pid", "$$") + "; exec sleep 60"), errors_));
  const pid_t helper = WrittenPid("pid");
  ASSERT_GT(helper, 0);
  programs_.StopAll(errors_);
  EXPECT_THAT(Texts(errors_), ElementsAre());
  EXPECT_EQ(kill(helper, 0), -1) << "stopped and reaped";
  EXPECT_EQ(errno, ESRCH);
}

// A starter that prints its ready text and ends (leaving a server behind, or having done its
// work) is ready, however soon it ends: whether the wait saw the text before the end or after
// must not matter. How it ended is judged when it is stopped.
TEST_F(LaunchTest, AHelperThatPrintedItsReadyTextIsReadyEvenIfItHasEndedSince) {
  ASSERT_TRUE(programs_.Start(Shell("echo serving; " + Writes("pid", "$$"), "serving"), errors_))
      << Texts(errors_).front();
  const pid_t helper = WrittenPid("pid");
  ASSERT_GT(helper, 0);
  ASSERT_TRUE(WaitUntil([&] { return HasEnded(helper); }));
  programs_.StopAll(errors_);
  EXPECT_THAT(Texts(errors_), ElementsAre());

  ASSERT_TRUE(programs_.Start(
      Shell("echo serving; " + Writes("failed", "$$") + "; exit 5", "serving"), errors_))
      << Texts(errors_).front();
  const pid_t failed = WrittenPid("failed");
  ASSERT_GT(failed, 0);
  ASSERT_TRUE(WaitUntil([&] { return HasEnded(failed); }));
  programs_.StopAll(errors_);
  EXPECT_THAT(
      Texts(errors_),
      ElementsAre("t.test.xml:3: error: <launch name=\"sh\">: /bin/sh exited with code 5 during "
                  "the test; it printed:\nserving\n"));
}

}  // namespace
}  // namespace plexus::testrun
