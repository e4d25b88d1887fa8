#include "reflect/idl_writer.h"
