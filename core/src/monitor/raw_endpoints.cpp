#include "monitor/raw_endpoints.h"
