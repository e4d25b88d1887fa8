#include "monitor/domain_view.h"
