// One OpenCL context per test process: ZRAK_DEVICE's device, or the default one. Throws
// (and so fails the test) when there is no OpenCL platform: never a skip.
#pragma once

#include "host/cl/context.h"

namespace zrak {
ClContext& test_cl_context();
}
