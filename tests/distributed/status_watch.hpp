// What the distributed tests' outside participants share: reading every
// role's status topic (node/peers.hpp: one per identity) to wait until a run
// is under way, and announcing a role the way a process does.
#pragma once

#include <chrono>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "common/dds/endpoints.hpp"
#include "common/dds/packet_header.hpp"
#include "node/peers.hpp"
#include "tests/distributed/harness.hpp"

namespace ugv::test {

/// Readers on the status topics of every identity.
class StatusWatch {
 public:
  explicit StatusWatch(const DdsParticipant& participant) {
    for (const std::string& identity : roleIdentities()) {
      readers_.push_back(std::make_unique<Reader<ugv_msgs::PeerStatus>>(participant, statusTopic(identity)));
    }
  }

  /// Every status received so far.
  std::vector<ugv_msgs::PeerStatus> takeAll() {
    std::vector<ugv_msgs::PeerStatus> all;
    for (auto& reader : readers_) {
      for (auto& status : reader->takeAll()) all.push_back(std::move(status));
    }
    return all;
  }

  /// Waits until every role of kRoles announced RUNNING.
  bool waitUntilRunning(std::chrono::seconds timeout) {
    std::set<std::string> running;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (running.size() < kRoles.size() && std::chrono::steady_clock::now() < deadline) {
      readers_.front()->waitForData(std::chrono::milliseconds(50));
      for (const auto& status : takeAll()) {
        if (status.state() == ugv_msgs::RUNNING) running.insert(status.role().to_string());
      }
    }
    return running.size() == kRoles.size();
  }

  /// Writers and samples of the run seen on these topics.
  int matchedWriters() const {
    int matched = 0;
    for (const auto& reader : readers_) matched += reader->matchedWriters();
    return matched;
  }

 private:
  std::vector<std::unique_ptr<Reader<ugv_msgs::PeerStatus>>> readers_;
};

/// A status claiming `role` in run `run_id`, with sequence number `sequence`.
inline ugv_msgs::PeerStatus claimOf(const std::string& role, std::uint64_t run_id, std::uint32_t sequence,
                                    ugv_msgs::PeerState state = ugv_msgs::RUNNING) {
  ugv_msgs::PacketHeader header;
  header.run_id(run_id);
  header.sequence_number(sequence);
  ugv_msgs::PeerStatus claim;
  claim.header(header);
  claim.role(role);
  claim.state(state);
  return claim;
}

}  // namespace ugv::test
