// The one source of leash_test_pch (tests/CMakeLists.txt), the target that owns the precompiled gtest
// header every gtest executable reuses. It defines nothing.
#include <gtest/gtest.h>
