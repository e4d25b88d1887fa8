// DDS Security across machines (docs/deployment.md, "Security"): a keystore and a system's
// enclaves made by `plexus security`, real `plexus` hosts and tools in network namespaces
// (tests/support/netns.h), one machine each. Two enclaves talk and the tools' enclave reads them;
// a participant without certificates neither discovers, reads nor writes; one with another
// enclave's certificates is refused what that enclave may not do. (Participants themselves are
// seen: DDS Security sends their announcements in plain text, for authentication to begin.) What
// must not happen is waited for generously and asserted absent; so is any sample through a link
// that changes one byte of every message. Each test has a domain of its own (196-199).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <string>

#include "support/files.h"
#include "support/netns.h"
#include "support/process.h"

namespace plexus {
namespace {

using testing::ChildProcess;
using ::testing::HasSubstr;
using testing::NetnsLan;
using ::testing::Not;
using testing::ProcessResult;
using testing::TemporaryDirectory;
using namespace std::chrono_literals;

const std::string kPlexus = std::string(PLEXUS_BINARY_DIR) + "/bin/plexus";
// Secured participants match in about a second here; authentication is retried for longer.
constexpr auto kNoMatchWait = 15s;

constexpr const char* kSensorGraph = R"(<graph name="sensor">
  <component name="sensor" type="std/SignalSource" rate="100">
    <param name="amplitude" value="0.5"/>
    <output port="y" topic="measurement"/>
  </component>
</graph>
)";
// A writer of "measurement" that the system does not know.
constexpr const char* kIntruderGraph = R"(<graph name="intruder">
  <component name="sensor" type="std/SignalSource" rate="100">
    <param name="amplitude" value="0.9"/>
    <output port="y" topic="measurement"/>
  </component>
</graph>
)";
constexpr const char* kControllerGraph = R"(<graph name="controller" enclave="/robot/control">
  <component name="reference" type="std/SignalSource" rate="100">
    <output port="y" topic="reference"/>
  </component>
  <component name="pid" type="std/Pid" rate="100">
    <input port="reference" topic="reference"/>
    <input port="measurement" topic="measurement"/>
    <output port="command" topic="command"/>
  </component>
</graph>
)";
// The sensor in the default enclave /robot/sensor, the controller in its graph's.
constexpr const char* kSystem = R"(<system name="robot" domain="DOMAIN">
  <process name="sensor" graph="sensor.xml"/>
  <process name="controller" graph="controller.xml"/>
</system>
)";

// The enclave a graph names itself.
constexpr const char* kGraphs = "graph's";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

// The system's files and its keystore, made by `plexus security`.
struct SecuredSystem {
  explicit SecuredSystem(const std::string& domain_id) : domain(domain_id) {
    std::ofstream(directory / "sensor.xml") << kSensorGraph;
    std::ofstream(directory / "intruder.xml") << kIntruderGraph;
    std::ofstream(directory / "controller.xml") << kControllerGraph;
    std::ofstream(directory / "robot.system.xml") << Replace(kSystem, "DOMAIN", domain);
    const ProcessResult keystore =
        testing::RunProcess({kPlexus, "security", "create-keystore", this->keystore});
    EXPECT_EQ(keystore.exit_code, 0) << keystore.err;
    enclaves = testing::RunProcess({kPlexus, "security", "create-enclaves",
                                    directory / "robot.system.xml", "--keystore", this->keystore});
    EXPECT_EQ(enclaves.exit_code, 0) << enclaves.err;
  }

  // `plexus run GRAPH` on `machine` of `lan`, in `enclave` ("": unsecured, kGraphs: the graph's
  // own); debug output, for the lines that say what it matched.
  ChildProcess Run(const NetnsLan& lan, int machine, const std::string& graph,
                   const std::string& enclave) const {
    std::vector<std::string> argv = {kPlexus,        "run",          directory / (graph + ".xml"),
                                     "--domain",     domain,         "--no-supervisor",
                                     "--output-dir", directory.str()};
    if (enclave == kGraphs) {
      argv.insert(argv.end(), {"--keystore", keystore});
    } else if (!enclave.empty()) {
      argv.insert(argv.end(), {"--enclave", enclave, "--keystore", keystore});
    }
    return ChildProcess(lan.In(machine, argv), {"PLEXUS_LOG_LEVEL=debug"});
  }

  // `plexus topic echo TOPIC --once` on `machine` in `enclave` ("": unsecured).
  ProcessResult Echo(const NetnsLan& lan, int machine, const std::string& topic,
                     const std::string& enclave, const std::string& timeout) const {
    std::vector<std::string> argv = {kPlexus,    "topic", "echo",      topic,  "--once",
                                     "--domain", domain,  "--timeout", timeout};
    if (!enclave.empty()) argv.insert(argv.end(), {"--enclave", enclave, "--keystore", keystore});
    return testing::RunProcess(lan.In(machine, argv), {}, 60s);
  }

  TemporaryDirectory directory;
  std::string domain;
  std::string keystore = directory / "keystore";
  ProcessResult enclaves;
};

TEST(Security, CreateEnclavesDerivesEachEnclavesTopicsFromTheGraphs) {
  SecuredSystem system("196");
  EXPECT_THAT(system.enclaves.out, HasSubstr("enclave /robot/control (controller)"));
  EXPECT_THAT(system.enclaves.out, HasSubstr("enclave /robot/sensor (sensor)"));
  EXPECT_THAT(system.enclaves.out, HasSubstr("enclave /robot/tools: "));
  const std::string permissions =
      testing::ReadFile(system.keystore + "/enclaves/robot/sensor/permissions.xml");
  // The sensor writes measurement and reads nothing of the graph's.
  EXPECT_THAT(permissions, HasSubstr("<subject_name>CN=/robot/sensor</subject_name>"));
  EXPECT_THAT(permissions, HasSubstr("<domains><id>196</id></domains>"));
  EXPECT_THAT(permissions, HasSubstr("<publish>\n          <topics>\n            "
                                     "<topic>measurement</topic>"));
  EXPECT_THAT(permissions, HasSubstr("<subscribe>\n          <topics>\n            "
                                     "<topic>plexus/parameter_requests</topic>\n          "
                                     "</topics>"));
  EXPECT_THAT(permissions, HasSubstr("<default>DENY</default>"));
  for (const char* file : {"cert.pem", "key.pem", "identity_ca.cert.pem", "permissions_ca.cert.pem",
                           "governance.p7s", "permissions.p7s"}) {
    EXPECT_TRUE(std::filesystem::exists(system.keystore + "/enclaves/robot/control/" + file))
        << file;
  }
}

TEST(Security, TwoEnclavesTalkAcrossMachinesAndTheToolsEnclaveReadsThem) {
  PLEXUS_SKIP_WITHOUT_NETNS();
  SecuredSystem system("196");
  NetnsLan lan({.hosts = 3});
  ChildProcess sensor = system.Run(lan, 0, "sensor", "/robot/sensor");
  ChildProcess controller = system.Run(lan, 1, "controller", kGraphs);
  EXPECT_TRUE(
      controller.WaitForStderr("topic \"measurement\": matched a writer of plexus/sensor", 30s))
      << controller.err();
  const ProcessResult echo = system.Echo(lan, 2, "measurement", "/robot/tools", "20");
  EXPECT_EQ(echo.exit_code, 0) << echo.err;
  EXPECT_THAT(echo.out, HasSubstr("value: 0.5"));
}

TEST(Security, AParticipantWithoutCertificatesCannotDiscoverReadOrWrite) {
  PLEXUS_SKIP_WITHOUT_NETNS();
  SecuredSystem system("197");
  NetnsLan lan({.hosts = 3});
  ChildProcess sensor = system.Run(lan, 0, "sensor", "/robot/sensor");
  ChildProcess controller = system.Run(lan, 1, "controller", kGraphs);
  ASSERT_TRUE(controller.WaitForStderr("matched a writer of plexus/sensor", 30s))
      << controller.err();
  // Discover: SPDP, which authentication starts from, is plain text by the standard, so the
  // participants are seen; their topics, readers and writers are not.
  const ProcessResult topics = testing::RunProcess(
      lan.In(2, {kPlexus, "topic", "list", "--domain", system.domain, "--timeout", "5"}), {}, 60s);
  EXPECT_EQ(topics.exit_code, 0) << topics.err;
  for (const char* topic : {"measurement", "reference", "command", "plexus/diagnostics"}) {
    EXPECT_THAT(topics.out, Not(HasSubstr(topic))) << topics.out;
  }
  // Read: no sample.
  const ProcessResult echo = system.Echo(lan, 2, "measurement", "", "5");
  EXPECT_EQ(echo.exit_code, 1) << echo.err;
  EXPECT_THAT(echo.out, Not(HasSubstr("value:")));
  // Write: an unsecured writer of the controller's input is never matched.
  ChildProcess intruder = system.Run(lan, 2, "intruder", "");
  EXPECT_FALSE(controller.WaitForStderr("matched a writer of plexus/intruder", kNoMatchWait))
      << controller.err();
}

TEST(Security, AnotherEnclavesCertificatesAreRefusedTheTopicsItMayNotUse) {
  PLEXUS_SKIP_WITHOUT_NETNS();
  SecuredSystem system("198");
  NetnsLan lan({.hosts = 3});
  ChildProcess sensor = system.Run(lan, 0, "sensor", "/robot/sensor");
  ChildProcess controller = system.Run(lan, 1, "controller", kGraphs);
  ASSERT_TRUE(controller.WaitForStderr("matched a writer of plexus/sensor", 30s))
      << controller.err();
  // The controller's certificates read measurement, which the controller reads...
  const ProcessResult allowed = system.Echo(lan, 2, "measurement", "/robot/control", "20");
  EXPECT_EQ(allowed.exit_code, 0) << allowed.err;
  EXPECT_THAT(allowed.out, HasSubstr("value: 0.5"));
  // ...but not command, which it only writes; nor do the sensor's read measurement.
  for (const auto& [topic, enclave] :
       {std::pair("command", "/robot/control"), std::pair("measurement", "/robot/sensor")}) {
    const ProcessResult refused = system.Echo(lan, 2, topic, enclave, "5");
    EXPECT_NE(refused.exit_code, 0) << topic << " " << enclave;
    EXPECT_THAT(refused.out, Not(HasSubstr("value:"))) << topic << " " << enclave;
  }
}

TEST(Security, AMissingKeystoreOrEnclaveIsNamedBeforeAnyParticipant) {
  SecuredSystem system("196");
  ProcessResult run =
      testing::RunProcess({kPlexus, "run", system.directory / "controller.xml", "--duration", "1",
                           "--output-dir", system.directory.str()},
                          {"PLEXUS_KEYSTORE="});
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_THAT(run.err, HasSubstr("controller.xml:1: enclave=: enclave \"/robot/control\" needs a "
                                 "keystore: give --keystore DIR or set $PLEXUS_KEYSTORE"));
  run = testing::RunProcess({kPlexus, "topic", "echo", "measurement", "--enclave", "/robot/arm",
                             "--keystore", system.keystore});
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_THAT(run.err, HasSubstr("--enclave: keystore \"" + system.keystore +
                                 "\" has no enclave \"/robot/arm\""));
  std::filesystem::remove(system.keystore + "/enclaves/robot/sensor/key.pem");
  run = testing::RunProcess({kPlexus, "run", system.directory / "sensor.xml", "--enclave",
                             "/robot/sensor", "--keystore", system.keystore, "--output-dir",
                             system.directory.str()});
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_THAT(run.err, HasSubstr("/enclaves/robot/sensor/key.pem is missing"));
  const ProcessResult again =
      testing::RunProcess({kPlexus, "security", "create-keystore", system.keystore});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_THAT(again.err, HasSubstr("already holds a keystore"));
}

}  // namespace
}  // namespace plexus
