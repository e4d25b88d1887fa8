// How a child process ended, in the words of the messages that report it (`plexus test`'s
// helper programs, `plexus launch`'s processes).
#pragma once

#include <string>

namespace plexus::util {

// A waitpid() status: "exited with code 3", "was killed by signal 9 (Killed)".
std::string DescribeWaitStatus(int status);

}  // namespace plexus::util
