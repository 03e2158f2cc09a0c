#pragma once
/// @file
/// Always-on invariant checks (tier 2 of docs/architecture.md, "Errors"): a failed check is a bug
/// in sketchnav, never a reaction to bad input. It prints the condition, file and line to stderr
/// and aborts, in every build type.

namespace sketchnav::core::internal {
/// Prints "sketchnav: internal error: file:line: check failed: cond (msg)" and aborts.
[[noreturn]] void CheckFailed(const char* file, int line, const char* condition, const char* msg);
}  // namespace sketchnav::core::internal

/// Aborts with file and line if `cond` is false.
#define SKETCHNAV_CHECK(cond)                                                          \
  do {                                                                                 \
    if (!(cond)) ::sketchnav::core::internal::CheckFailed(__FILE__, __LINE__, #cond, ""); \
  } while (false)

/// As SKETCHNAV_CHECK, with a message (a C string) printed alongside.
#define SKETCHNAV_CHECK_MSG(cond, msg)                                                    \
  do {                                                                                    \
    if (!(cond)) ::sketchnav::core::internal::CheckFailed(__FILE__, __LINE__, #cond, msg); \
  } while (false)
