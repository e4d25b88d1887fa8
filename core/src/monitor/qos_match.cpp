#include "monitor/qos_match.h"
