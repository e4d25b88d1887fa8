#include "reflect/value_text.h"
