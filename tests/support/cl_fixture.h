// One OpenCL context per test process: ZRAK_DEVICE's device, or the default one. Throws
// (and so fails the test) when there is no OpenCL platform: never a skip.
#pragma once

#include "host/cl/context.h"

namespace zrak {
ClContext& test_cl_context();

// Two devices of one kind (the same platform, name and driver), for the multi-device tests
// (tests/cl/multi_device_test.cpp): CTest runs them under POCL_DEVICES="pthread pthread",
// which makes PoCL list two CPU devices. Fewer than two alike is a failure naming that
// variable, never a skip.
const ClContexts& test_two_cl_contexts();
}
