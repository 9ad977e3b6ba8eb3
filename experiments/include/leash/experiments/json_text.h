#pragma once
/// @file json_text.h
/// JSON as text for results files and messages.

#include <string>

#include <nlohmann/json.hpp>

namespace leash::experiments {

/// `j` as text, compact (`indent` -1) or indented by `indent` spaces. Paths and messages are bytes,
/// not always UTF-8 (a folder named "x\xff"): invalid UTF-8 becomes U+FFFD instead of an exception.
inline std::string dumpJson(const nlohmann::json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace leash::experiments
