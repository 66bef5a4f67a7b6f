#pragma once
// One result type for the whole C++ stack: an outcome code plus a message, in the spirit of
// move_base_flex's outcome codes. Every code enum used with it
//   - is an `enum class` whose values are named kCamelCase (the stack's one enum style),
//   - has `kOk = 0` as its success value,
//   - has a `const char* toString(Code)` in the same namespace (snake_case names, found by ADL).
// Results that carry data (a plan, a velocity command, the cells an event changed) derive
// from Result<Code> and add their fields.

#include <string>
#include <utility>

namespace e2map
{

/// Outcome code plus a human-readable message (empty or informative on success, the reason
/// on failure).
template <typename Code>
struct Result
{
  Code code{Code::kOk};  ///< outcome; Code::kOk is success
  std::string message;   ///< what happened, or why it failed

  /// True when code == Code::kOk.
  bool ok() const { return code == Code::kOk; }
  /// A successful result with an optional message.
  static Result success(std::string msg = {}) { return Result{Code::kOk, std::move(msg)}; }
  /// A failed result with its code and reason.
  static Result failure(Code failure_code, std::string msg) { return Result{failure_code, std::move(msg)}; }
};

/// Codes of calls that only succeed or fail for a general reason (file and parameter I/O).
enum class ErrorCode
{
  kOk = 0,
  kNotFound,      ///< a file, key or object does not exist
  kInvalidInput,  ///< malformed or inconsistent input (the message names it)
  kIoError,       ///< reading or writing failed at the operating-system level
  kInternal       ///< a bug or an unexpected exception
};

/// snake_case name of an ErrorCode ("ok", "not_found", ...).
inline const char* toString(ErrorCode code)
{
  switch (code)
  {
    case ErrorCode::kOk:
      return "ok";
    case ErrorCode::kNotFound:
      return "not_found";
    case ErrorCode::kInvalidInput:
      return "invalid_input";
    case ErrorCode::kIoError:
      return "io_error";
    case ErrorCode::kInternal:
      return "internal";
  }
  return "unknown";
}

/// The general-purpose result (I/O, parameters).
using Status = Result<ErrorCode>;

}  // namespace e2map
