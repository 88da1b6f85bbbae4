// Process-level helpers of the distributed tests: launching the built
// executables (ugv_sim, the four roles, ugv_merge) with their output in log
// files, waiting for them with deadlines, a DDS domain of their own per test
// process, and reading files.
//
// Every child is killed when its Children set goes out of scope, so a failed
// test leaves no process behind. All traffic uses the default loopback
// profile, found by the processes in the source tree.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/participant.hpp"

extern char** environ;

namespace ugv::test {

inline const std::vector<std::string> kRoles = {"sensor", "channel", "controller", "actuator"};

inline std::string binary(const std::string& name) { return std::string(UGV_BINARY_DIR) + "/" + name; }
inline std::string scenario(const std::string& name) {
  return std::string(UGV_SOURCE_DIR) + "/deploy/scenarios/" + name + ".yaml";
}

inline std::string readText(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

/// Rows (lines after the header) in the CSV file `path`; 0 while it does
/// not exist.
inline long rowsIn(const std::string& path) {
  const std::string text = readText(path);
  long lines = 0;
  for (char c : text) lines += c == '\n' ? 1 : 0;
  return lines > 0 ? lines - 1 : 0;
}

/// A fresh, empty folder under /tmp for one test.
/// A participant of the default (loopback) profile in `domain`: a stranger
/// on the run's topics (rogue and contest tests).
inline ParticipantOptions loopbackParticipant(int domain) {
  ParticipantOptions o;
  o.profile_file = std::string(UGV_SOURCE_DIR) + "/deploy/profiles/loopback.xml";
  o.domain_id = domain;
  return o;
}

inline std::string freshDir(const std::string& name) {
  const std::string dir = "/tmp/ugv_distributed_test_" + std::to_string(::getpid()) + "_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// A DDS domain no other test process on this host holds: claimed with an
/// flock on /tmp/ugv_test_domain_<id>.lock, kept until the process exits.
inline int claimDomain() {
  const int start = static_cast<int>(::getpid() % 200);
  for (int i = 0; i < 200; ++i) {
    const int domain = 20 + (start + i) % 200;
    const std::string lock = "/tmp/ugv_test_domain_" + std::to_string(domain) + ".lock";
    const int fd = ::open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0) return domain;  // fd stays open: lock held
    if (fd >= 0) ::close(fd);
  }
  throw std::runtime_error("no free DDS test domain");
}

/// Children launched by one test; kills the survivors when destroyed.
class Children {
 public:
  Children() = default;
  Children(const Children&) = delete;
  Children& operator=(const Children&) = delete;
  ~Children() {
    for (auto& [name, pid] : running_) ::kill(pid, SIGKILL);
    for (auto& [name, pid] : running_) ::waitpid(pid, nullptr, 0);
  }

  /// Starts `exe` with `args`, stdout and stderr to `log`; `name` it.
  void launch(const std::string& name, const std::string& exe, const std::vector<std::string>& args,
              const std::string& log) {
    std::vector<std::string> argv_text{exe};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    pid_t pid = 0;
    const int error = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (error != 0) throw std::runtime_error("cannot start " + exe);
    running_[name] = pid;
  }

  void signal(const std::string& name, int signal_number) { ::kill(running_.at(name), signal_number); }

  /// Exit status of `name` (128 + n if killed by signal n), or nullopt if it
  /// is still running after `timeout`.
  std::optional<int> wait(const std::string& name, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    const pid_t pid = running_.at(name);
    for (;;) {
      int status = 0;
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        running_.erase(name);
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

 private:
  std::map<std::string, pid_t> running_;
};

/// Runs `exe` to completion (at most `timeout`); its exit status, -1 on timeout.
inline int runToEnd(const std::string& exe, const std::vector<std::string>& args, const std::string& log,
                    std::chrono::milliseconds timeout = std::chrono::seconds(60)) {
  Children child;
  child.launch("main", exe, args, log);
  return child.wait("main", timeout).value_or(-1);
}

/// The scenario arguments shared by ugv_sim, the roles and ugv_merge.
inline std::vector<std::string> scenarioArgs(const std::string& name, const std::vector<std::string>& sets) {
  std::vector<std::string> args{"--config", scenario(name)};
  for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
  return args;
}

/// Starts `roles` of a distributed run of `name` in `domain`, parts in `dir`;
/// `extra` goes to every process (e.g. --secure PKI).
inline void startRoles(Children& children, const std::vector<std::string>& roles, const std::string& name,
                       const std::vector<std::string>& sets, int domain, const std::string& dir,
                       const std::vector<std::string>& extra = {}) {
  for (const std::string& role : roles) {
    std::vector<std::string> args = scenarioArgs(name, sets);
    args.insert(args.end(), {"--domain", std::to_string(domain), "--out", dir});
    args.insert(args.end(), extra.begin(), extra.end());
    children.launch(role, binary("ugv_" + role), args, dir + "/" + role + ".log");
  }
}

}  // namespace ugv::test
