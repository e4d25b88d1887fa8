#include "monitor/topic_statistics.h"
