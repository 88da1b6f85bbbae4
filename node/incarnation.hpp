// Incarnations: a process restarted with the same command (after a crash, a
// kill -9, a reboot) is a new incarnation of its role in the same --out
// folder. It never touches what its earlier incarnations wrote: incarnation
// n writes its own files,
//
//   n = 1:  <part>.csv      <role>.stats.yaml      (a run without restarts)
//   n > 1:  <part>.<n>.csv  <role>.<n>.stats.yaml
//
// and its stats file (written at start and again at the end) records n, so
// where a process restarted is marked by the files themselves: the first
// slot of <part>.<n>.csv. ugv_merge merges the incarnations of each part
// (node/part_history.hpp).
//
// A folder holds one run: a process refuses (ConfigError) a folder whose
// stats files are of another run id (another scenario, --set or --seed).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ugv {

/// `file` ("actuator.csv", "actuator.stats.yaml") as incarnation n writes
/// it: unchanged for 1, "<stem>.<n>.<ext>" (ext: what follows the first dot)
/// otherwise.
std::string incarnationFile(const std::string& file, int incarnation);

/// The incarnations present in `directory` of `file` (as named for
/// incarnation 1), ascending, with the paths of their files.
struct IncarnationFile {
  int incarnation = 1;
  std::string path;
};
std::vector<IncarnationFile> incarnationsOf(const std::string& directory, const std::string& file);

/// Claims the next incarnation of `role` in `directory` (an existing
/// folder): the first n whose stats file does not exist yet, created
/// exclusively, so two processes never share one. Throws ConfigError if a
/// stats file in the folder is of a run other than `run_id_text`, and
/// std::runtime_error if the folder cannot be written.
int claimIncarnation(const std::string& directory, const std::string& role, const std::string& run_id_text);

}  // namespace ugv
