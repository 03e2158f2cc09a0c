#pragma once
// Helpers for end-to-end tests of the real `sketchnav` binary: run it, capture stdout, stderr and
// the exit code, in a per-test temporary folder.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/schema_check.hpp"

namespace sketchnav::testing {

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}



/// A fresh folder per test under the system temp dir, removed afterwards.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("sketchnav_cli_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" +
            info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  void Write(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
  }

  /// Runs `sketchnav args...` in the test folder.
  RunResult Run(const std::vector<std::string>& args) const {
    std::string cmd = "cd " + ShellQuote(dir_.string()) + " && " + ShellQuote(SKETCHNAV_BINARY);
    for (const std::string& a : args) cmd += " " + ShellQuote(a);
    cmd += " >" + ShellQuote((dir_ / ".stdout").string()) + " 2>" +
           ShellQuote((dir_ / ".stderr").string());
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = Slurp(dir_ / ".stdout");
    r.err = Slurp(dir_ / ".stderr");
    std::filesystem::remove(dir_ / ".stdout");
    std::filesystem::remove(dir_ / ".stderr");
    return r;
  }

  /// Files in the test folder other than `inputs` (outputs, temporaries).
  std::vector<std::string> NewFiles(const std::vector<std::string>& inputs) const {
    std::vector<std::string> found;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) {
      const std::string name = e.path().filename().string();
      if (std::find(inputs.begin(), inputs.end(), name) == inputs.end()) found.push_back(name);
    }
    std::sort(found.begin(), found.end());
    return found;
  }

  std::filesystem::path dir_;
};

/// Number of lines in `s` (a trailing newline does not start a new line).
/// A 10 m x 6 m two-room plan at 5 cm/px as a binary PGM (220 x 140 px): 4 px outer walls and
/// a dividing wall at x 5.4-5.6 m with a 1 m door (rows 60..80) whose open leaf is drawn, a 1 px
/// line from the hinge jamb as long as the gap (a bare gap would be an `opening`).
inline std::string TwoRoomPgm() {
  std::string s = "P5\n220 140\n255\n";
  for (int r = 0; r < 140; ++r) {
    for (int c = 0; c < 220; ++c) {
      const bool outer = (c >= 10 && c < 14) || (c >= 206 && c < 210) || (r >= 10 && r < 14) ||
                         (r >= 126 && r < 130);
      const bool inside_box = c >= 10 && c < 210 && r >= 10 && r < 130;
      const bool divider = c >= 108 && c < 112 && !(r >= 60 && r < 80);
      const bool leaf = r == 60 && c >= 112 && c < 132;
      s.push_back(static_cast<char>((inside_box && (outer || divider || leaf)) ? 0 : 255));
    }
  }
  return s;
}

inline int LineCount(const std::string& s) {
  int n = 0;
  for (char c : s) n += (c == '\n');
  if (!s.empty() && s.back() != '\n') ++n;
  return n;
}

}  // namespace sketchnav::testing
