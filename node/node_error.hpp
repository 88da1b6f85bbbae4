// Exit statuses of the distributed processes (ugv_sensor, ugv_channel,
// ugv_controller, ugv_actuator) and the exception that carries one out of a
// process's run to nodeMain (node/node.hpp).
//
//   0    the run finished
//   1    runtime failure (anything not listed below)
//   2    configuration error (kConfigErrorExitCode, as ugv_sim)
//   3    start-up failure: a peer did not show up within run.startup_timeout_s
//        (under --secure, e.g. because it failed to authenticate: the reason
//        says how many did), or DDS-Security refused this participant
//   4    a peer was lost mid-run (silent for kPeerSilenceLimit)
//   5    a role was contested: a second participant claimed a bound role or
//        this process's own (PeerSet::contested()); lock-step ends at once,
//        real time runs on with the actuator safely stopped
//   128+n  stopped by signal n (SIGINT 130, SIGTERM 143), files complete
#pragma once

#include <stdexcept>
#include <string>

namespace ugv {

inline constexpr int kExitRuntimeFailure = 1;
inline constexpr int kExitStartupTimeout = 3;
inline constexpr int kExitPeerLost = 4;
inline constexpr int kExitRoleContested = 5;
inline constexpr int kExitSignalBase = 128;

/// Ends a process's run with `exitCode()`; what() is the reason, logged and
/// recorded in the process's stats file.
class NodeAbort : public std::runtime_error {
 public:
  NodeAbort(int exit_code, const std::string& reason) : std::runtime_error(reason), exit_code_(exit_code) {}
  int exitCode() const { return exit_code_; }

 private:
  int exit_code_;
};

}  // namespace ugv
