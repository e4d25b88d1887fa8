// Checks that a file is a whole ELF shared object for this machine before dlopen() maps it. The
// dynamic loader maps a file's segments as its program headers describe them; a file cut short
// (half-copied, or still being written by the linker) then faults with SIGBUS the moment the
// loader touches a page past its end, killing the process. Reading the headers first turns that
// into one sentence naming the file.
#pragma once

#include <string>

#include "plexus/status.h"

namespace plexus::internal {

// OK when `path` holds an ELF shared object of this machine's class, byte order and
// architecture whose program headers, segments and section headers all lie within the file.
Status CheckSharedObjectFile(const std::string& path);

}  // namespace plexus::internal
