#pragma once
/// @file bounded_read.h
/// Reading user files in bounded time and memory: every reader of a results folder's JSON
/// (`leash merge`, `leash gate` and its baselines) and the gate files go through these.

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace leash::experiments {

/// Deepest nesting of arrays and objects a summary.json may have (leash writes 5 levels).
inline constexpr int kMaxSummaryDepth = 64;

/// The whole text of `file`, read in chunks and no further than `limit` bytes (so a huge file or
/// /dev/zero costs no more than the limit). `what` names the file's role ("a gate file"). Throws
/// InputError "FILE: is a directory, not WHAT", "FILE: cannot read WHAT (no such file or no
/// permission)", "FILE: larger than LIMIT bytes, the limit for WHAT", "FILE: cannot read WHAT".
std::string readFileLimited(const std::string& file, std::uintmax_t limit, const std::string& what);

/// Parses `text` (the content of `file`) as JSON nested at most `max_depth` levels. Throws InputError
/// "FILE: nested deeper than N levels", "FILE: not valid JSON (...)" for a syntax error and for a
/// number out of double range (1e999), never nlohmann's own exceptions.
nlohmann::json parseJsonLimited(const std::string& text, const std::string& file, int max_depth);

/// readFileLimited(file, kMaxSummaryBytes, "a summary.json") parsed by parseJsonLimited with
/// kMaxSummaryDepth: the JSON of a summary.json, not yet checked against its schema.
nlohmann::json readSummaryFile(const std::string& file);

}  // namespace leash::experiments
