// SKELETON: replaced by the real implementation before commit.
#include "cli/arguments.h"
#include "cli/commands.h"

namespace plexus::cli {

int NewCommand(const std::vector<std::string>&) { return kExitFailed; }

}  // namespace plexus::cli
