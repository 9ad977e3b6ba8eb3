#pragma once
// Shared assertion of the metrics tests: `f()` throws std::invalid_argument with exactly `message`.

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace leash::metrics::test_util {

template <class F>
void expectInvalidArgument(F&& f, const std::string& message) {
  try {
    f();
    FAIL() << "expected std::invalid_argument: " << message;
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

}  // namespace leash::metrics::test_util
