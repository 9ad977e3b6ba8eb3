#include "leash/core/error.h"

namespace leash {

ParamError::ParamError(std::string field, std::string message)
    : std::invalid_argument(field + ": " + message), field_(std::move(field)), message_(std::move(message)) {}

ParamError ParamError::prefixed(const std::string& prefix) const {
  if (prefix.empty()) return *this;
  return ParamError(field_.empty() ? prefix : prefix + "." + field_, message_);
}

}  // namespace leash
