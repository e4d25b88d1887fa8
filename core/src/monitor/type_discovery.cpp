#include "monitor/type_discovery.h"
