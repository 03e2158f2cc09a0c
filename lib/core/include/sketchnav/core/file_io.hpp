#pragma once
/// @file
/// File reading with size limits, atomic writes (temp file in the same folder + rename), and the
/// SHA-256 digest used to identify source files.

#include <cstdint>
#include <string>
#include <vector>

#include "sketchnav/core/status.hpp"

namespace sketchnav::core {

/// Reads a whole file. Errors: missing, unreadable, a directory, or larger than `max_bytes`.
Result<std::string> ReadFile(const std::string& path, uint64_t max_bytes = 1ull << 31);

/// Writes `bytes` to `path` atomically: a temporary file beside it is written, flushed and renamed
/// over `path`, so readers see the old file or the complete new one, never a part. On error no
/// temporary file is left behind.
Status WriteFileAtomic(const std::string& path, const std::string& bytes);

/// A set of outputs written together: everything is computed into memory first, then `Commit`
/// writes each file atomically. If any write fails, the files already written by this commit are
/// removed, so a failed command leaves no new outputs behind.
class OutputSet {
 public:
  /// Queues `bytes` for `path`. Paths must be distinct (checked by Commit).
  void Add(std::string path, std::string bytes);
  /// Writes all queued files; on error removes what it wrote.
  Status Commit();
  /// The queued paths in order.
  std::vector<std::string> Paths() const;

 private:
  std::vector<std::pair<std::string, std::string>> files_;
};

/// SHA-256 of `bytes` as 64 lowercase hex digits.
std::string Sha256Hex(const std::string& bytes);

/// The extension of `path` in lower case, without the dot ("" if none): "plan.PNG" -> "png".
std::string LowerExtension(const std::string& path);

}  // namespace sketchnav::core
