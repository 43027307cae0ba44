#pragma once
// Shared by the tests that run the creep executable (CREEP_EXE, set by CMake).
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "helpers.hpp"

namespace creepdem::study::testing {

struct CliResult {
  int rc = -1;
  std::string out, err;
};

// Runs `creep ARGS` (from `cwd` when given), its stdout and stderr kept in `dir`.
inline CliResult creep(const std::string& args, const std::string& dir,
                       const std::string& cwd = "") {
  const std::string o = dir + "/stdout", e = dir + "/stderr";
  const std::string cd = cwd.empty() ? "" : "cd " + cwd + " && ";
  const int rc = std::system((cd + CREEP_EXE + " " + args + " > " + o + " 2> " + e).c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, read_text(o), read_text(e)};
}

inline std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

}  // namespace creepdem::study::testing
