// The system file reader: one valid example and one invalid example per rule, each error with its
// file:line and, for names, the valid choices.
#include "launch/system_xml.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "support/files.h"

namespace plexus::launch {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;
using testing::TemporaryDirectory;

// A directory with two graph files the systems below name.
class SystemXmlTest : public ::testing::Test {
 protected:
  SystemXmlTest() {
    for (const char* name : {"a.xml", "b.xml"}) std::ofstream(directory_ / name) << "<graph/>";
  }

  // Loads `text` as the file system.xml of the directory; the errors as "file:line: error: ...",
  // with the directory taken out.
  std::vector<std::string> Errors(const std::string& text) {
    loaded_ = LoadSystemText(text, directory_ / "system.xml");
    std::vector<std::string> messages;
    for (const Diagnostic& error : loaded_.errors) {
      std::string message = error.ToString();
      for (std::size_t at; (at = message.find(directory_.str() + "/")) != std::string::npos;) {
        message.erase(at, directory_.str().size() + 1);
      }
      messages.push_back(message);
    }
    return messages;
  }

  TemporaryDirectory directory_;
  LoadedSystem loaded_;
};

TEST_F(SystemXmlTest, ReadsMachinesProcessesArgumentsAndPolicies) {
  EXPECT_THAT(Errors(R"(<system name="robot" domain="12">
  <machine name="laptop" address="10.0.0.1"/>
  <machine name="pi" address="10.0.0.2"/>
  <arg value="--sim"/>
  <process name="control" machine="laptop" graph="a.xml" restart="on-failure" max_restarts="2"
           restart_delay_ms="250" stop_timeout_ms="1500">
    <arg value="--duration"/>
    <arg value="10"/>
  </process>
  <process name="drives" machine="pi" graph="b.xml" host="pi"/>
</system>)"),
              IsEmpty());
  const SystemSpec& system = loaded_.system;
  EXPECT_EQ(system.name, "robot");
  EXPECT_EQ(system.domain_id, 12);
  ASSERT_EQ(system.machines.size(), 2u);
  EXPECT_EQ(system.machines[1].address, "10.0.0.2");
  ASSERT_EQ(system.processes.size(), 2u);
  const ProcessSpec& control = system.processes[0];
  EXPECT_EQ(control.name, "control");
  EXPECT_EQ(control.machine, "laptop");
  EXPECT_EQ(control.graph_file, directory_ / "a.xml");
  EXPECT_EQ(control.restart, RestartPolicy::kOnFailure);
  EXPECT_EQ(control.max_restarts, 2);
  EXPECT_EQ(control.restart_delay_ns, 250'000'000);
  EXPECT_EQ(control.stop_timeout_ns, 1'500'000'000);
  std::vector<std::string> args;
  for (const ArgumentSpec& arg : control.args) args.push_back(arg.value);
  // The system's own <arg>s come first.
  EXPECT_THAT(args, ElementsAre("--sim", "--duration", "10"));
  EXPECT_EQ(control.args[1].where.line, 7);
  const ProcessSpec& drives = system.processes[1];
  EXPECT_EQ(drives.host, "pi");
  EXPECT_EQ(drives.restart, RestartPolicy::kNever);
  EXPECT_EQ(drives.stop_timeout_ns, 5'000'000'000);
}

TEST_F(SystemXmlTest, WithoutMachinesProcessesNameNone) {
  EXPECT_THAT(Errors(R"(<system><process name="only" graph="a.xml"/></system>)"), IsEmpty());
  EXPECT_EQ(loaded_.system.name, "system");  // the file's name without .xml
  EXPECT_EQ(loaded_.system.processes[0].machine, "");
}

TEST_F(SystemXmlTest, MalformedXmlAndWrongRootSayWhere) {
  EXPECT_THAT(Errors("<system>\n<process name=\"a\" graph=\"a.xml\">\n</system>"),
              ElementsAre("system.xml:2: error: malformed XML: an end tag does not match the open "
                          "element (at <process>)"));
  EXPECT_THAT(Errors("<graph/>"), ElementsAre("system.xml:1: error: root element is <graph>; a "
                                              "system file holds one <system> element"));
}

TEST_F(SystemXmlTest, UnknownElementsAndAttributesListTheValidOnes) {
  EXPECT_THAT(
      Errors(R"(<system domian="3">
  <proces name="a" graph="a.xml"/>
  <process name="b" graph="b.xml" restart_delay="5"><param value="x"/></process>
</system>)"),
      ElementsAre("system.xml:1: error: unknown attribute \"domian\" on <system>; did you mean "
                  "\"domain\"? valid attributes: name, domain",
                  "system.xml:2: error: unknown element <proces> in <system>; did you mean "
                  "<process>? valid elements: machine, process, arg",
                  "system.xml:3: error: unknown attribute \"restart_delay\" on <process>; did you "
                  "mean \"restart_delay_ms\"? valid attributes: name, machine, graph, host, "
                  "enclave, "
                  "restart, max_restarts, restart_delay_ms, stop_timeout_ms",
                  "system.xml:3: error: unknown element <param> in <process>; valid elements: "
                  "arg"));
}

TEST_F(SystemXmlTest, MissingAndBadValuesAreNamed) {
  EXPECT_THAT(
      Errors(R"(<system domain="300">
  <process graph="a.xml"/>
  <process name="b c" graph="b.xml" restart="sometimes"/>
  <process name="d" graph="a.xml" restart="always" max_restarts="-1" stop_timeout_ms="0"/>
  <process name="e"><arg/></process>
</system>)"),
      ElementsAre("system.xml:1: error: attribute domain of <system>: domain 300 is out of range "
                  "[0, 232]",
                  "system.xml:2: error: <process> is missing required attribute \"name\"",
                  "system.xml:3: error: process name \"b c\" is not valid: use letters, digits, _ "
                  "and -",
                  "system.xml:3: error: attribute restart of <process>: value \"sometimes\" is "
                  "not one of: never, on-failure, always",
                  "system.xml:4: error: attribute max_restarts of <process>: value -1 is out of "
                  "range: it must be >= 0",
                  "system.xml:4: error: attribute stop_timeout_ms of <process>: 0 ms is not "
                  "positive",
                  "system.xml:5: error: <process> is missing required attribute \"graph\"",
                  "system.xml:5: error: <arg> is missing required attribute \"value\""));
}

TEST_F(SystemXmlTest, RestartSettingsWithoutARestartPolicyAreRefused) {
  EXPECT_THAT(Errors(R"(<system><process name="a" graph="a.xml" max_restarts="3"/></system>)"),
              ElementsAre("system.xml:1: error: max_restarts means nothing with restart=\"never\" "
                          "(the default); give restart=\"on-failure\" or restart=\"always\""));
}

TEST_F(SystemXmlTest, DuplicateNamesGiveBothLines) {
  EXPECT_THAT(Errors(R"(<system>
  <machine name="pi" address="10.0.0.2"/>
  <machine name="pi" address="10.0.0.3"/>
  <process name="a" machine="pi" graph="a.xml"/>
  <process name="a" machine="pi" graph="b.xml"/>
</system>)"),
              ElementsAre("system.xml:3: error: duplicate machine \"pi\"; first at " +
                              std::string("system.xml:2"),
                          "system.xml:5: error: duplicate process \"a\"; first at system.xml:4"));
}

TEST_F(SystemXmlTest, MachinesMustBeDeclaredAndNamed) {
  EXPECT_THAT(Errors(R"(<system>
  <machine name="laptop" address="10.0.0.1"/>
  <process name="a" machine="lptop" graph="a.xml"/>
  <process name="b" graph="b.xml"/>
</system>)"),
              ElementsAre("system.xml:3: error: unknown machine \"lptop\"; did you mean "
                          "\"laptop\"? declared machines: laptop",
                          "system.xml:4: error: <process> is missing required attribute "
                          "\"machine\" (the system declares machines: laptop)"));
  EXPECT_THAT(Errors(R"(<system><process name="a" machine="pi" graph="a.xml"/></system>)"),
              ElementsAre("system.xml:1: error: machine \"pi\" is not declared: the system has no "
                          "<machine> elements"));
}

TEST_F(SystemXmlTest, AMissingGraphFileIsNamedWithItsPath) {
  EXPECT_THAT(Errors(R"(<system><process name="a" graph="c.xml"/></system>)"),
              ElementsAre("system.xml:1: error: graph file c.xml does not exist (a relative "
                          "graph= is relative to the system file)"));
}

TEST_F(SystemXmlTest, ASystemWithoutProcessesIsRefused) {
  EXPECT_THAT(Errors("<system name=\"empty\"/>"),
              ElementsAre("system.xml:1: error: a system names at least one <process>"));
}

TEST_F(SystemXmlTest, SystemFilesAreKnownByTheirRoot) {
  EXPECT_TRUE(IsSystemText("<!-- a robot -->\n<system name=\"x\"/>"));
  EXPECT_FALSE(IsSystemText("<graph name=\"x\"/>"));
  EXPECT_FALSE(IsSystemText("<system"));
}

}  // namespace
}  // namespace plexus::launch
