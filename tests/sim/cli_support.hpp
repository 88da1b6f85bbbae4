// What the command-line tests share: running the built ugv_sim (or another
// built program) and reading what it wrote.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ugv::test {

inline const std::string kSim = std::string(UGV_BINARY_DIR) + "/ugv_sim";
inline const std::string kScenarios = std::string(UGV_SOURCE_DIR) + "/deploy/scenarios/";

struct Outcome {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

/// `program` with `args` (a shell word list), to the end.
inline Outcome runProgram(const std::string& program, const std::string& args) {
  Outcome outcome;
  FILE* pipe = popen((program + " " + args + " 2>&1").c_str(), "r");
  if (!pipe) return outcome;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) outcome.output.append(buffer, n);
  const int status = pclose(pipe);
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return outcome;
}

/// ugv_sim with `args`, to the end.
inline Outcome run(const std::string& args) { return runProgram(kSim, args); }

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// <build>/cli_test_<name>, removed (ugv_sim creates it).
inline std::string freshDir(const std::string& name) {
  const std::string dir = std::string(UGV_BINARY_DIR) + "/cli_test_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace ugv::test
