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
inline int LineCount(const std::string& s) {
  int n = 0;
  for (char c : s) n += (c == '\n');
  if (!s.empty() && s.back() != '\n') ++n;
  return n;
}

}  // namespace sketchnav::testing
