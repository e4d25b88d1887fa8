#include "monitor/expectation.h"
