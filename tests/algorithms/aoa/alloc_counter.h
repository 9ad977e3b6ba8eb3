#pragma once
/// @file alloc_counter.h
/// Heap allocation counting for the tests (alloc_counter.cc replaces the global operator new).

namespace leash::aoa::test {

/// Number of calls to the global operator new (all forms) since program start.
long allocationCount();

}  // namespace leash::aoa::test
