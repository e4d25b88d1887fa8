#include "cli/tool_options.h"
