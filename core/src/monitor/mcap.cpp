#include "monitor/mcap.h"
