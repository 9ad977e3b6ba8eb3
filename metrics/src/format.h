#pragma once
// Internal: number formatting for error messages (shortest round-trip-free form, 6 significant digits).

#include <sstream>
#include <string>

namespace leash::metrics::internal {

template <class T>
std::string str(T value) {
  std::ostringstream os;
  os << value;
  return os.str();
}

}  // namespace leash::metrics::internal
