// `plexus new plugin` as users run it: what it writes, and what it refuses. That what it writes
// builds and passes its tests is proven by tests/sdk/CMakeLists.txt (in tree, from the same
// templates rendered by CMake, which WritesExactlyWhatTheInTreeBuildBuilds ties to this command)
// and by sdk_install_test.cmake (out of tree, with the installed command).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "support/files.h"
#include "support/process.h"

namespace plexus {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using testing::ProcessResult;
using testing::ReadFile;
using testing::RunProcess;
using testing::TemporaryDirectory;

const std::string kPlexus = std::string(PLEXUS_BINARY_DIR) + "/bin/plexus";

std::set<std::string> FilesIn(const fs::path& folder) {
  std::set<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file()) files.insert(fs::relative(entry.path(), folder).string());
  }
  return files;
}

TEST(NewPlugin, WritesExactlyWhatTheInTreeBuildBuilds) {
  TemporaryDirectory directory;
  ProcessResult result = RunProcess({kPlexus, "new", "plugin", "sdk_rendered_plugin", "--component",
                                     "RenderedFilter", "--output-dir", directory.str()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const fs::path written = directory / "sdk_rendered_plugin";
  const fs::path rendered = PLEXUS_RENDERED_PLUGIN_DIR;
  ASSERT_EQ(FilesIn(written), FilesIn(rendered));
  for (const std::string& file : FilesIn(rendered)) {
    EXPECT_EQ(ReadFile(written / file), ReadFile(rendered / file)) << file;
  }
}

TEST(NewPlugin, NamesEverythingAfterNameByDefaultAndSaysWhatToDoNext) {
  TemporaryDirectory directory;
  ProcessResult result =
      RunProcess({kPlexus, "new", "plugin", "low_pass", "--output-dir", directory.str()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const fs::path folder = directory / "low_pass";
  EXPECT_EQ(FilesIn(folder),
            (std::set<std::string>{"CMakeLists.txt", "README.md", "graph.xml", "low_pass.cpp",
                                   "low_pass.h", "low_pass_test.cpp", "plugin.cpp"}));
  EXPECT_THAT(ReadFile(folder / "graph.xml"), HasSubstr("type=\"low_pass/LowPass\""));
  EXPECT_THAT(ReadFile(folder / "low_pass.h"), HasSubstr("class LowPass final"));
  EXPECT_THAT(
      result.out,
      AllOf(HasSubstr("wrote plugin low_pass (component type low_pass/LowPass)"),
            HasSubstr("  low_pass_test.cpp\n"), HasSubstr("cmake -S " + folder.string() + " -B ")));
}

TEST(NewPlugin, DerivesFileNamesFromTheComponentClass) {
  TemporaryDirectory directory;
  ProcessResult result = RunProcess({kPlexus, "new", "plugin", "acme", "--component",
                                     "PIDController", "--output-dir", directory.str()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(fs::exists(directory / "acme/pid_controller.h"));
  EXPECT_THAT(ReadFile(directory / "acme/plugin.cpp"),
              HasSubstr("plugin.Add<acme::PIDController>(\n      \"acme/PIDController\""));
}

TEST(NewPlugin, NeverOverwrites) {
  TemporaryDirectory directory;
  fs::create_directories(directory / "taken");
  std::ofstream(directory / "taken/keep.txt") << "mine";
  ProcessResult result =
      RunProcess({kPlexus, "new", "plugin", "taken", "--output-dir", directory.str()});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err, "plexus: " + (directory / "taken") +
                            " already exists; plexus new never overwrites (remove it or choose "
                            "another NAME or --output-dir)\n");
  EXPECT_EQ(FilesIn(directory / "taken"), std::set<std::string>{"keep.txt"});
}

TEST(NewPlugin, RefusesBadNamesWithTheRule) {
  TemporaryDirectory directory;
  for (const char* name : {"LowPass", "2fast", "low__pass", "low_", "low-pass", ""}) {
    ProcessResult result =
        RunProcess({kPlexus, "new", "plugin", name, "--output-dir", directory.str()});
    EXPECT_EQ(result.exit_code, 3) << name;
    EXPECT_EQ(result.err,
              std::string("plexus: plugin NAME must be snake_case (lowercase letters, digits and "
                          "single underscores, starting with a letter), such as low_pass, not \"") +
                  name + "\"\n");
  }
  ProcessResult keyword = RunProcess({kPlexus, "new", "plugin", "int"});
  EXPECT_EQ(keyword.exit_code, 3);
  EXPECT_EQ(keyword.err,
            "plexus: plugin NAME \"int\" is a C++ keyword or a target name CMake reserves\n");
  ProcessResult reserved = RunProcess({kPlexus, "new", "plugin", "plexus_more"});
  EXPECT_EQ(reserved.exit_code, 3);
  EXPECT_THAT(reserved.err, HasSubstr("starts with \"plexus\", which Plexus' own plugins use"));
  for (const char* type : {"lowPass", "Low_Pass", "Low-Pass"}) {
    ProcessResult result = RunProcess({kPlexus, "new", "plugin", "ok", "--component", type});
    EXPECT_EQ(result.exit_code, 3) << type;
    EXPECT_EQ(result.err, std::string("plexus: --component must be a CamelCase C++ class name "
                                      "(letters and digits, starting with an uppercase letter), "
                                      "such as LowPass, not \"") +
                              type + "\"\n");
  }
  EXPECT_TRUE(FilesIn(directory.str()).empty());
}

TEST(NewPlugin, UsageErrorsAndHelp) {
  ProcessResult help = RunProcess({kPlexus, "new", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out, AllOf(HasSubstr("Usage: plexus new plugin NAME [options]"),
                              HasSubstr("--component TYPE"), HasSubstr("--output-dir DIR")));
  ProcessResult no_kind = RunProcess({kPlexus, "new"});
  EXPECT_EQ(no_kind.exit_code, 3);
  EXPECT_EQ(no_kind.err,
            "plexus: new makes one kind of thing, a plugin: plexus new plugin NAME [options] (see "
            "plexus new --help)\n");
  ProcessResult no_name = RunProcess({kPlexus, "new", "plugin"});
  EXPECT_EQ(no_name.exit_code, 3);
  EXPECT_EQ(no_name.err, "plexus: new plugin needs exactly one NAME (see plexus new --help)\n");
  ProcessResult bad_option = RunProcess({kPlexus, "new", "plugin", "x", "--force"});
  EXPECT_EQ(bad_option.exit_code, 3);
  EXPECT_THAT(bad_option.err, HasSubstr("unknown option --force"));
}

}  // namespace
}  // namespace plexus
