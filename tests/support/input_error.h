// Catches the zrak::InputError a call throws, for tests of bad input.
#pragma once

#include <catch2/catch.hpp>

#include <string>

#include "host/core/check.h"

namespace zrak::test {

// The message of the zrak::InputError that `f` throws; anything else fails the test, because a
// loader must turn every bad input into an InputError.
template <typename F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const zrak::InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("threw a non-InputError: " << e.what());
  } catch (...) {
    FAIL("threw something that is not a std::exception");
  }
  FAIL("did not throw");
  return {};
}

}  // namespace zrak::test
