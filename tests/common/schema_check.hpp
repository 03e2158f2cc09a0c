#pragma once
// The project's JSON files checked against their schemas in formats/ by an independent validator
// (python3-jsonschema through tests/tools/validate_json.py, run with /usr/bin/python3).

#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace sketchnav::testing {

/// `s` in single quotes for /bin/sh.
inline std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

/// Exit status of the validator on `files` against formats/`schema` (e.g.
/// "region_graph.schema.json"): 0 when every file conforms, else non-zero; -1 if it did not run.
/// Its messages go to stderr, so a failing test shows why.
inline int ValidateAgainstSchema(const std::string& schema, const std::vector<std::string>& files) {
  std::string cmd = "/usr/bin/python3 " +
                    ShellQuote(std::string(SKETCHNAV_SOURCE_DIR) + "/tests/tools/validate_json.py") +
                    " " + ShellQuote(std::string(SKETCHNAV_SOURCE_DIR) + "/formats/" + schema);
  for (const std::string& f : files) cmd += " " + ShellQuote(f);
  cmd += " 1>&2";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace sketchnav::testing
