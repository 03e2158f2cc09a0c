#include "sketchnav/core/status.hpp"

#include <cstdio>
#include <cstdlib>

namespace sketchnav::core {

Status Status::WithFile(std::string file, int line) const {
  Status copy = *this;
  if (copy.file_.empty()) {
    copy.file_ = std::move(file);
    copy.line_ = line;
  }
  return copy;
}

Status Status::WithContext(const std::string& prefix) const {
  Status copy = *this;
  copy.message_ = prefix + ": " + message_;
  return copy;
}

std::string Status::ToString() const {
  if (file_.empty()) return message_;
  if (line_ > 0) return file_ + ":" + std::to_string(line_) + ": " + message_;
  return file_ + ": " + message_;
}

namespace internal {
void CheckFailed(const char* file, int line, const char* condition, const char* msg) {
  // The one place the library writes to stderr: the process is about to abort on a bug.
  std::string text = std::string("sketchnav: internal error: ") + file + ":" + std::to_string(line) +
                     ": check failed: " + condition;
  if (msg != nullptr && msg[0] != '\0') text += std::string(" (") + msg + ")";
  text += "\n";
  std::fputs(text.c_str(), stderr);
  std::abort();
}
}  // namespace internal

}  // namespace sketchnav::core
