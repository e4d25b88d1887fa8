// The system check with real graphs and the real std plugin: every graph validated with its own
// file:line, the processes' arguments, and the topics between processes (one writer, same type,
// exported, DDS request/offered QoS), each refusal naming both sides. One valid and one invalid
// example per rule.
#include "launch/system_check.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "launch/system_xml.h"
#include "runtime/plugin_loader.h"
#include "support/files.h"

namespace plexus::launch {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using testing::TemporaryDirectory;

// A writer of topic "signal" (std/SignalSource) whose <topic> carries `qos`.
std::string Writer(const std::string& qos, const std::string& topic = "signal") {
  return "<graph name=\"writer\">\n  <topic name=\"" + topic + "\" " + qos +
         "/>\n  <component name=\"wave\" type=\"std/SignalSource\" rate=\"100\">\n"
         "    <output port=\"y\" topic=\"" +
         topic + "\"/>\n  </component>\n</graph>\n";
}

// A reader of topic "signal" (std/Gain) whose <topic> carries `qos`.
std::string Reader(const std::string& qos) {
  return "<graph name=\"reader\">\n  <topic name=\"signal\" " + qos +
         "/>\n  <component name=\"gain\" type=\"std/Gain\">\n"
         "    <input port=\"u\" topic=\"signal\"/>\n    <output port=\"y\" topic=\"scaled\"/>\n"
         "  </component>\n</graph>\n";
}

const char* kTwoProcesses = R"(<system name="pair">
  <process name="source" graph="writer.xml"/>
  <process name="sink" graph="reader.xml"/>
</system>
)";

class SystemCheckTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    catalog_ = new internal::PluginCatalog(std::vector<std::string>{PLEXUS_BUILD_PLUGIN_DIR});
    catalog_->LoadAll();
  }
  static void TearDownTestSuite() { delete catalog_; }

  void Write(const std::string& name, const std::string& text) {
    std::ofstream(directory_ / name) << text;
  }

  // Checks system.xml (`system`) of the directory; the errors with the directory taken out.
  std::vector<std::string> Check(const std::string& system,
                                 const ArgumentReader& reader = NoArguments) {
    Write("system.xml", system);
    loaded_ = LoadSystemFile(directory_ / "system.xml");
    EXPECT_THAT(loaded_.errors, IsEmpty());
    checked_ = CheckSystem(loaded_.system, *catalog_, reader);
    std::vector<std::string> messages;
    for (const Diagnostic& error : checked_.errors) {
      std::string message = error.ToString();
      for (std::size_t at; (at = message.find(directory_.str() + "/")) != std::string::npos;) {
        message.erase(at, directory_.str().size() + 1);
      }
      messages.push_back(message);
    }
    return messages;
  }

  static ProcessArguments NoArguments(const std::vector<std::string>&) { return {}; }

  static inline internal::PluginCatalog* catalog_ = nullptr;
  TemporaryDirectory directory_;
  LoadedSystem loaded_;
  CheckedSystem checked_;
};

const std::string kBothSides =
    "process \"sink\" (reader.xml:4 gain.u; <topic> at reader.xml:2) reads it, process "
    "\"source\" (writer.xml:4 wave.y; <topic> at writer.xml:2) writes it";

TEST_F(SystemCheckTest, MatchingGraphsCheckAndGetTheirRunArguments) {
  Write("writer.xml", Writer("reliability=\"reliable\" deadline_ms=\"10\" liveliness_ms=\"100\""));
  Write("reader.xml", Reader("reliability=\"best_effort\" deadline_ms=\"20\" "
                             "liveliness_ms=\"200\" depth=\"8\""));
  EXPECT_THAT(Check(R"(<system domain="7">
  <process name="source" graph="writer.xml"><arg value="--sim"/></process>
  <process name="sink" graph="reader.xml"/>
</system>)"),
              IsEmpty());
  ASSERT_EQ(checked_.processes.size(), 2u);
  EXPECT_THAT(checked_.processes[0]->run_arguments,
              ElementsAre("run", directory_ / "writer.xml", "--domain", "7", "--sim"));
  EXPECT_TRUE(checked_.processes[1]->validation.graph.has_value());
}

TEST_F(SystemCheckTest, GraphErrorsComeWithTheGraphsOwnFileAndLine) {
  Write("writer.xml", Writer("depth=\"0\""));
  Write("reader.xml", Reader(""));
  EXPECT_THAT(Check(kTwoProcesses),
              ElementsAre("writer.xml:2: error: attribute depth of <topic>: depth 0 is out of "
                          "range [1, 2147483647]"));
  Write("writer.xml", Writer("").replace(Writer("").find("std/SignalSource"), 16, "std/Signal"));
  EXPECT_THAT(Check(kTwoProcesses), ElementsAre(HasSubstr("writer.xml:3: error: component \"wave\" "
                                                          "(std/Signal): unknown component type")));
}

TEST_F(SystemCheckTest, ABestEffortWriterForAReliableReaderIsRefused) {
  Write("writer.xml", Writer("reliability=\"best_effort\""));
  Write("reader.xml", Reader("reliability=\"reliable\""));
  EXPECT_THAT(Check(kTwoProcesses),
              ElementsAre("system.xml:3: error: topic \"signal\": the reader requests reliable, "
                          "the writer offers best_effort; " +
                          kBothSides +
                          "; DDS never matches a best-effort writer with a reliable reader: "
                          "declare the same reliability in both graphs"));
}

TEST_F(SystemCheckTest, ADeadlineLongerThanTheReadersOrNoneIsRefused) {
  Write("reader.xml", Reader("deadline_ms=\"20\""));
  Write("writer.xml", Writer("deadline_ms=\"20\""));
  EXPECT_THAT(Check(kTwoProcesses), IsEmpty());
  Write("writer.xml", Writer("deadline_ms=\"50\""));
  EXPECT_THAT(Check(kTwoProcesses),
              ElementsAre("system.xml:3: error: topic \"signal\": the reader requests a deadline "
                          "of 20 ms, the writer offers 50 ms; " +
                          kBothSides +
                          "; DDS matches only a writer whose deadline_ms is at most the reader's"));
  Write("writer.xml", Writer(""));
  EXPECT_THAT(Check(kTwoProcesses),
              ElementsAre(HasSubstr("requests a deadline of 20 ms, the writer offers none")));
}

TEST_F(SystemCheckTest, ALivelinessLeaseLongerThanTheReadersOrNoneIsRefused) {
  Write("reader.xml", Reader("liveliness_ms=\"100\""));
  Write("writer.xml", Writer("liveliness_ms=\"50\""));
  EXPECT_THAT(Check(kTwoProcesses), IsEmpty());
  Write("writer.xml", Writer(""));
  EXPECT_THAT(Check(kTwoProcesses),
              ElementsAre("system.xml:3: error: topic \"signal\": the reader requests a "
                          "liveliness lease of 100 ms, the writer offers none; " +
                          kBothSides +
                          "; DDS matches only a writer whose liveliness_ms is at most the "
                          "reader's"));
}

TEST_F(SystemCheckTest, DifferentTypesAreRefused) {
  Write("writer.xml", Writer("", "reset"));
  Write("reader.xml", R"(<graph name="reader">
  <component name="dog" type="std/Watchdog">
    <input port="alive" topic="reset"/>
    <input port="reset" topic="reset"/>
    <output port="tripped" topic="tripped"/>
  </component>
</graph>
)");
  EXPECT_THAT(Check(kTwoProcesses),
              ElementsAre("system.xml:3: error: topic \"reset\": written as plexus::msg::Scalar "
                          "but read as plexus::msg::Flag; process \"sink\" (reader.xml:3 "
                          "dog.alive; default QoS) reads it, process \"source\" (writer.xml:4 "
                          "wave.y; <topic> at writer.xml:2) writes it; DDS matches only the same "
                          "type"));
}

TEST_F(SystemCheckTest, ATopicNotExportedByEitherSideIsRefused) {
  Write("writer.xml", Writer("export=\"false\""));
  Write("reader.xml", Reader(""));
  EXPECT_THAT(Check(kTwoProcesses),
              ElementsAre("system.xml:3: error: topic \"signal\": process \"source\" does not "
                          "export it (export=\"false\"), so it never leaves that process; " +
                          kBothSides + "; export it in both graphs"));
}

TEST_F(SystemCheckTest, ATopicWrittenInTwoProcessesIsRefused) {
  Write("writer.xml", Writer(""));
  Write("reader.xml", Reader(""));
  EXPECT_THAT(Check(R"(<system>
  <process name="one" graph="writer.xml"/>
  <process name="two" graph="writer.xml"/>
</system>)"),
              ElementsAre("system.xml:3: error: topic \"signal\" is written in two processes: "
                          "process \"two\" (writer.xml:4 wave.y; <topic> at writer.xml:2) and "
                          "process \"one\" (writer.xml:4 wave.y; <topic> at writer.xml:2); a "
                          "topic has one writer"));
}

TEST_F(SystemCheckTest, AProcessWithoutDdsSharesNoTopic) {
  Write("writer.xml", Writer("reliability=\"best_effort\""));
  Write("reader.xml", Reader("reliability=\"reliable\""));
  const ArgumentReader reader = [](const std::vector<std::string>& words) {
    return ProcessArguments{.dds = words.empty()};
  };
  EXPECT_THAT(Check(R"(<system>
  <process name="source" graph="writer.xml"><arg value="--no-dds"/></process>
  <process name="sink" graph="reader.xml"/>
</system>)",
                    reader),
              IsEmpty());
}

TEST_F(SystemCheckTest, HostPartsOfOneGraphAreLeftToTheGraphsOwnCheck) {
  Write("writer.xml", Writer(""));
  EXPECT_THAT(Check(R"(<system>
  <process name="one" graph="writer.xml" host="a"/>
  <process name="two" graph="writer.xml" host="b"/>
</system>)"),
              IsEmpty());
  EXPECT_THAT(checked_.processes[1]->run_arguments,
              ElementsAre("run", directory_ / "writer.xml", "--host", "b"));
}

TEST_F(SystemCheckTest, ArgumentsAreCheckedAndTheirSetsApplied) {
  Write("writer.xml", Writer(""));
  Write("reader.xml", Reader(""));
  const ArgumentReader reader = [](const std::vector<std::string>& words) {
    ProcessArguments read;
    if (words.size() == 2 && words[0] == "--set") read.overrides = {words[1]};
    if (words.size() == 1) read.problem = "unknown option " + words[0];
    return read;
  };
  EXPECT_THAT(Check(R"(<system domain="7">
  <process name="source" graph="writer.xml"><arg value="--set"/><arg value="wave.amplitude=x"/></process>
  <process name="sink" graph="reader.xml"><arg value="--domian"/></process>
  <process name="other" graph="reader.xml"><arg value="--domain=3"/><arg value="--host"/></process>
</system>)",
                    reader),
              ElementsAre(HasSubstr("system.xml:2: error: component \"wave\" (std/SignalSource) "
                                    "parameter \"amplitude\": value \"x\""),
                          "system.xml:3: error: process \"sink\": arguments of plexus run: "
                          "unknown option --domian",
                          "system.xml:4: error: <arg> \"--domain=3\": the system's domain=\"7\" "
                          "gives every process its domain",
                          "system.xml:4: error: <arg> \"--host\": give the host part with the "
                          "process' host= attribute"));
}

}  // namespace
}  // namespace plexus::launch
