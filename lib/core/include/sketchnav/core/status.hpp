#pragma once
/// @file
/// Errors of bad external input (tier 1 of docs/architecture.md, "Errors"): `Status` and
/// `Result<T>`.
///
/// A Status carries a code (which maps onto the tools' exit codes), a message that names the thing,
/// its value and the violated rule, and where known the file and the position in it. Library code
/// returns these; tools turn them into one stderr line and an exit code.

#include <optional>
#include <string>
#include <utility>
#include <variant>

#include "sketchnav/core/check.hpp"

namespace sketchnav::core {

/// Error categories. The numeric values are the process exit codes of the `sketchnav` tool.
enum class ErrorCode : int {
  kOk = 0,
  kUsage = 2,       ///< A flag or argument is malformed or missing.
  kBadInput = 3,    ///< An input file or value is invalid.
  kInfeasible = 4,  ///< The request is well-formed but cannot be satisfied (e.g. unreachable).
  kInternal = 5,    ///< Something failed that should not (I/O error writing outputs, ...).
};

/// The outcome of an operation that can fail on bad input. Cheap to copy when ok.
class [[nodiscard]] Status {
 public:
  /// An ok status.
  Status() = default;
  Status(ErrorCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }

  bool ok() const { return code_ == ErrorCode::kOk; }
  ErrorCode code() const { return code_; }
  const std::string& message() const { return message_; }
  /// The file the error is about ("" if none).
  const std::string& file() const { return file_; }
  /// 1-based line in `file()`, 0 if unknown.
  int line() const { return line_; }

  /// Returns a copy that names `file` (and optionally a 1-based `line`), unless one is named already.
  Status WithFile(std::string file, int line = 0) const;
  /// Returns a copy whose message is `prefix + ": " + message()`.
  Status WithContext(const std::string& prefix) const;

  /// "file:line: message", "file: message" or "message".
  std::string ToString() const;

 private:
  ErrorCode code_ = ErrorCode::kOk;
  std::string message_;
  std::string file_;
  int line_ = 0;
};

/// Shorthands for the common codes.
inline Status BadInput(std::string message) {
  return Status(ErrorCode::kBadInput, std::move(message));
}
inline Status UsageError(std::string message) {
  return Status(ErrorCode::kUsage, std::move(message));
}
inline Status Infeasible(std::string message) {
  return Status(ErrorCode::kInfeasible, std::move(message));
}
inline Status InternalError(std::string message) {
  return Status(ErrorCode::kInternal, std::move(message));
}

/// A value of type T, or the Status saying why there is none.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}  // NOLINT(runtime/explicit): implicit by design
  Result(Status status) : data_(std::move(status)) {  // NOLINT(runtime/explicit)
    SKETCHNAV_CHECK_MSG(!std::get<Status>(data_).ok(), "Result built from an ok Status");
  }

  bool ok() const { return std::holds_alternative<T>(data_); }
  /// The error; an ok Status if there is a value.
  Status status() const { return ok() ? Status() : std::get<Status>(data_); }

  const T& value() const& {
    SKETCHNAV_CHECK_MSG(ok(), "value() of a failed Result");
    return std::get<T>(data_);
  }
  T& value() & {
    SKETCHNAV_CHECK_MSG(ok(), "value() of a failed Result");
    return std::get<T>(data_);
  }
  T&& value() && {
    SKETCHNAV_CHECK_MSG(ok(), "value() of a failed Result");
    return std::get<T>(std::move(data_));
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  std::variant<T, Status> data_;
};

}  // namespace sketchnav::core

#define SKETCHNAV_INTERNAL_CONCAT2(a, b) a##b
#define SKETCHNAV_INTERNAL_CONCAT(a, b) SKETCHNAV_INTERNAL_CONCAT2(a, b)

/// Evaluates `expr` (a Status); returns it from the enclosing function if it is an error.
#define SKETCHNAV_RETURN_IF_ERROR(expr)              \
  do {                                               \
    ::sketchnav::core::Status sketchnav_st_ = (expr); \
    if (!sketchnav_st_.ok()) return sketchnav_st_;   \
  } while (false)

/// `SKETCHNAV_ASSIGN_OR_RETURN(auto x, Foo())`: evaluates a Result, returns its Status on error,
/// otherwise moves the value into the declaration `lhs`.
#define SKETCHNAV_ASSIGN_OR_RETURN(lhs, expr) \
  SKETCHNAV_INTERNAL_ASSIGN_OR_RETURN(SKETCHNAV_INTERNAL_CONCAT(sketchnav_res_, __LINE__), lhs, expr)
#define SKETCHNAV_INTERNAL_ASSIGN_OR_RETURN(tmp, lhs, expr) \
  auto tmp = (expr);                                        \
  if (!tmp.ok()) return tmp.status();                       \
  lhs = std::move(tmp).value()
