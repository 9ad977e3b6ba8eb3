#pragma once
/// @file error.h
/// The two exception types leash throws for things a user can fix.
///
/// - ParamError: an invalid parameter value (or an invalid combination), raised by a Params struct's
///   `validate()` and hence by every constructor that takes one. It carries the field's dotted path
///   relative to the struct that threw, so callers can prefix where the struct sits in a spec.
/// - InputError: bad input the user supplied (a spec file, a recording, a command-line value), with a
///   message that already names the file, line or field and what was expected. The CLI prints it and
///   exits with code 2.
/// Algorithm outcomes (no peak found, tracker lost) are status values, never exceptions.

#include <stdexcept>
#include <string>

namespace leash {

/// An invalid parameter: `field()` is the dotted path ("num_modes", "walls[1].reflection"),
/// `message()` says what was expected and what was given; `what()` is "field: message".
class ParamError : public std::invalid_argument {
 public:
  ParamError(std::string field, std::string message);

  /// Dotted path of the offending field, relative to the struct that threw.
  const std::string& field() const noexcept { return field_; }
  /// What was expected, including the value that was given.
  const std::string& message() const noexcept { return message_; }
  /// The same error with `prefix` + "." prepended to the field path (`prefix` empty: unchanged).
  ParamError prefixed(const std::string& prefix) const;

 private:
  std::string field_;
  std::string message_;
};

/// Bad user input; `what()` is the complete, user-facing message (file, line/field, expectation).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace leash
