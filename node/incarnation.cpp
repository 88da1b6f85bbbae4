#include "node/incarnation.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <regex>
#include <stdexcept>

#include "node/node_stats.hpp"
#include "scenario/config_error.hpp"

namespace ugv {

namespace {

std::string stemOf(const std::string& file) { return file.substr(0, file.find('.')); }
std::string extensionOf(const std::string& file) {
  const std::size_t dot = file.find('.');
  return dot == std::string::npos ? std::string() : file.substr(dot);
}

std::string escaped(const std::string& text) { return std::regex_replace(text, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)"); }

}  // namespace

std::string incarnationFile(const std::string& file, int incarnation) {
  return incarnation == 1 ? file : stemOf(file) + "." + std::to_string(incarnation) + extensionOf(file);
}

std::vector<IncarnationFile> incarnationsOf(const std::string& directory, const std::string& file) {
  const std::regex name("^" + escaped(stemOf(file)) + R"((\.([0-9]+))?)" + escaped(extensionOf(file)) + "$");
  std::vector<IncarnationFile> found;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    const std::string filename = entry.path().filename().string();
    std::smatch match;
    if (!std::regex_match(filename, match, name)) continue;
    const int n = match[2].matched ? std::stoi(match[2].str()) : 1;
    if (n >= 1) found.push_back({n, entry.path().string()});
  }
  std::sort(found.begin(), found.end(),
            [](const IncarnationFile& a, const IncarnationFile& b) { return a.incarnation < b.incarnation; });
  return found;
}

int claimIncarnation(const std::string& directory, const std::string& role, const std::string& run_id_text) {
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    const std::string path = entry.path().string();
    if (path.size() < 11 || path.compare(path.size() - 11, 11, ".stats.yaml") != 0) continue;
    std::string other_run;
    try {
      other_run = readNodeStats(path).run_id;
    } catch (const std::runtime_error&) {
      continue;  // a stats file being written right now, or foreign: the merge judges it
    }
    if (other_run != run_id_text) {
      throw ConfigError(directory, "--out",
                        "a folder of this run (" + run_id_text + "), but " + entry.path().filename().string() +
                            " is of run " + other_run +
                            " (another scenario, --set or --seed): give another --out or empty it");
    }
  }
  for (int n = 1;; ++n) {
    const std::string path = directory + "/" + incarnationFile(statsFileName(role), n);
    const int fd = ::open(path.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::close(fd);
      return n;
    }
    if (errno != EEXIST) throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
  }
}

}  // namespace ugv
