// The files `plexus new plugin` writes: sdk/templates/plugin/*.in, embedded at build time by
// cmake/PlexusEmbedTemplates.cmake. Paths and texts hold @PLACEHOLDER@s (new_command.cpp lists
// them), replaced exactly as CMake's configure_file(@ONLY) does, so that tests/sdk can build the
// same templates in tree and compare.
#pragma once

#include <span>
#include <string_view>

namespace plexus::cli {

struct FileTemplate {
  std::string_view path;  // relative to the new plugin's folder, e.g. "@COMPONENT_FILE@.h"
  std::string_view text;
};

std::span<const FileTemplate> PluginTemplates();

}  // namespace plexus::cli
