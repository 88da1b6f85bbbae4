// ugv_monitor: a live look at a distributed run, in the spirit of
// `ros2 node list` and `ros2 topic hz`: each role's participant and state,
// each topic's rate and age, the run's slot and, with --config, the live
// tracking error. A passive reader: it writes nothing on any topic, so it
// never claims a role, and its readers are best effort, so no writer ever
// waits for it (not even while it is suspended).
//
//   ugv_monitor --domain D [--profile P] [--config SCENARIO.yaml]... [--once] [--listen-s S]
//               [--foxglove [HOST:]PORT] [--foxglove-buffer-kb KB] [--secure PKI]
//
// --foxglove also serves the run's telemetry topics (idl/ugv_telemetry.idl)
// to Foxglove over its WebSocket protocol (monitor/foxglove_server.hpp) on
// HOST:PORT (default 127.0.0.1:8765), and at the end prints what it served;
// a client with more than --foxglove-buffer-kb queued loses the messages
// that come until it has read below that (counted).
//
// Without --once it prints a snapshot every second until Ctrl-C. With --once
// it listens --listen-s seconds (default 2), prints one snapshot and exits 0,
// or 1 if nothing at all was heard (with a message naming the domain and
// profile). Exit status 2: a bad option or configuration.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/endpoints.hpp"
#include "common/dds/telemetry_converters.hpp"
#include "monitor/foxglove_server.hpp"
#include "monitor/run_watch.hpp"
#include "node/peers.hpp"
#include "node/node_options.hpp"
#include "scenario/config_error.hpp"

namespace ugv {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void requestStop(int) { g_stop = 1; }

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string participantText(const SenderId& sender) {
  std::string text;
  for (int i = 0; i < 12; ++i) text += fmt::format("{:02x}", sender.guid[i]);
  return text;
}

const char* stateName(ugv_msgs::PeerState state) {
  switch (state) {
    case ugv_msgs::STARTING: return "STARTING";
    case ugv_msgs::READY: return "READY";
    case ugv_msgs::RUNNING: return "RUNNING";
    case ugv_msgs::DONE: return "DONE";
  }
  return "?";
}

/// Best effort: the run's writers never wait for the monitor, even a
/// suspended one; a deep history absorbs a slow poll.
ReaderOptions observer() {
  ReaderOptions options;
  options.max_samples = 100000;
  options.delivery = Delivery::kLatestOnly;  // best effort: never holds a writer back
  return options;
}

/// A reader of one slot topic that feeds the watch.
template <typename T>
struct Tap {
  explicit Tap(const DdsParticipant& participant) : reader(participant, observer()) {}
  template <typename OnSample>
  void drain(RunWatch& watch, std::int64_t now, OnSample&& on_sample) {
    for (const T& sample : reader.takeAll()) {
      watch.sample(TopicTraits<T>::kDefaultTopic, sample.header().generation_slot(), sample.header().run_id(), now);
      on_sample(sample);
    }
  }
  Reader<T> reader;
};

/// A reader of one telemetry topic that feeds the Foxglove server.
template <typename Msg>
struct TelemetryTap {
  explicit TelemetryTap(const DdsParticipant& participant) : reader(participant, observer()) {}
  void drain(RunWatch& watch, std::int64_t now, std::vector<FoxgloveMessage>& batch) {
    for (const Msg& sample : reader.takeAll()) {
      watch.sample(TopicTraits<Msg>::kDefaultTopic, sample.header().generation_slot(), sample.header().run_id(), now);
      encodeTelemetry(fromMsg(sample), sample.ts_s(), batch);
    }
  }
  Reader<Msg> reader;
};

/// The telemetry topics and the server they feed (--foxglove).
struct FoxgloveBridge {
  FoxgloveBridge(const DdsParticipant& participant, const FoxgloveServer::Options& options)
      : server(options), plant(participant), controller(participant), links(participant), actuator(participant) {}
  void drain(RunWatch& watch, std::int64_t now) {
    std::vector<FoxgloveMessage> batch;
    plant.drain(watch, now, batch);
    controller.drain(watch, now, batch);
    links.drain(watch, now, batch);
    actuator.drain(watch, now, batch);
    if (!batch.empty()) server.publish(std::move(batch));
  }
  std::string summary() const {
    const FoxgloveServer::Stats s = server.stats();
    return fmt::format("foxglove: {} clients now, {} served, {} refused; {} messages published, {} sent, "
                       "{} dropped (slow clients), {} bad requests\n",
                       s.clients, s.connections, s.refused, s.messages_published, s.messages_sent,
                       s.messages_dropped, s.bad_requests);
  }
  FoxgloveServer server;
  TelemetryTap<ugv_msgs::PlantTelemetry> plant;
  TelemetryTap<ugv_msgs::ControllerTelemetry> controller;
  TelemetryTap<ugv_msgs::LinkTelemetry> links;
  TelemetryTap<ugv_msgs::ActuatorTelemetry> actuator;
};

struct Options {
  int domain = 0;
  std::string profile = "deploy/profiles/loopback.xml";
  std::string profile_name;
  std::vector<std::string> config_files;
  std::string secure_dir;  ///< --secure: read with the monitor's read-only identity
  bool once = false;
  double listen_s = 2.0;
  std::optional<HostPort> foxglove;  ///< --foxglove
  std::size_t foxglove_buffer_kb = FoxgloveServer::kDefaultSendBufferLimit / 1024;
};

int monitor(const Options& options) {
  ParticipantOptions dds;
  std::optional<ReferenceTrajectory> reference;
  double ts_s = 0.01;
  try {
    NodeOptions participant;
    participant.domain = options.domain;
    participant.profile = options.profile;
    participant.profile_name = options.profile_name;
    participant.secure_dir = options.secure_dir;
    dds = participantOptions(participant, "monitor");
    if (!options.config_files.empty()) {
      const ScenarioConfig config = loadScenario(options.config_files);
      reference.emplace(config.reference);
      ts_s = config.ts_s;
    }
  } catch (const ConfigError& e) {
    spdlog::error("config error: {}", e.what());
    return kConfigErrorExitCode;
  }
  DdsParticipant participant(dds);
  Tap<ugv_msgs::SensorPacket> sensor_packets(participant);
  Tap<ugv_msgs::SensorFrame> sensor_frames(participant);
  Tap<ugv_msgs::ControlPacket> control_packets(participant);
  Tap<ugv_msgs::ControlFrame> control_frames(participant);
  Tap<ugv_msgs::AppliedInputPacket> applied_inputs(participant);
  // One status topic per role identity (node/peers.hpp), read as one.
  std::vector<std::unique_ptr<Reader<ugv_msgs::PeerStatus>>> statuses;
  for (const std::string& identity : roleIdentities()) {
    statuses.push_back(std::make_unique<Reader<ugv_msgs::PeerStatus>>(participant, statusTopic(identity), observer()));
  }
  std::unique_ptr<FoxgloveBridge> foxglove;
  std::vector<std::string> topics = {
      TopicTraits<ugv_msgs::SensorPacket>::kDefaultTopic,  TopicTraits<ugv_msgs::SensorFrame>::kDefaultTopic,
      TopicTraits<ugv_msgs::ControlPacket>::kDefaultTopic, TopicTraits<ugv_msgs::ControlFrame>::kDefaultTopic,
      TopicTraits<ugv_msgs::AppliedInputPacket>::kDefaultTopic, TopicTraits<ugv_msgs::PeerStatus>::kDefaultTopic};
  if (options.foxglove) {
    FoxgloveServer::Options server;
    server.address = *options.foxglove;
    server.send_buffer_limit = options.foxglove_buffer_kb * 1024;
    foxglove = std::make_unique<FoxgloveBridge>(participant, server);
    // The address as clients reach it (the port chosen if 0 was given).
    std::printf("foxglove: serving ws://%s:%u (foxglove.websocket.v1)\n", server.address.host.c_str(),
                static_cast<unsigned>(foxglove->server.port()));
    std::fflush(stdout);
    for (const char* topic : {TopicTraits<ugv_msgs::PlantTelemetry>::kDefaultTopic,
                              TopicTraits<ugv_msgs::ControllerTelemetry>::kDefaultTopic,
                              TopicTraits<ugv_msgs::LinkTelemetry>::kDefaultTopic,
                              TopicTraits<ugv_msgs::ActuatorTelemetry>::kDefaultTopic}) {
      topics.push_back(topic);
    }
  }
  const std::int64_t start = nowNs();
  RunWatch watch(options.domain, topics, start, reference, ts_s);
  const auto ignore = [](const auto&) {};
  std::int64_t next_print = start + (options.once ? static_cast<std::int64_t>(options.listen_s * 1e9) : 1'000'000'000);
  while (!g_stop) {
    const std::int64_t now = nowNs();
    sensor_packets.drain(watch, now, [&](const ugv_msgs::SensorPacket& p) {
      watch.reading(p.header().generation_slot(), RangeBearing{p.range(), p.bearing()}, now);
    });
    sensor_frames.drain(watch, now, ignore);
    control_packets.drain(watch, now, ignore);
    control_frames.drain(watch, now, ignore);
    applied_inputs.drain(watch, now, ignore);
    if (foxglove) foxglove->drain(watch, now);
    for (auto& status : statuses) {
      for (const Received<ugv_msgs::PeerStatus>& r : status->takeAllWithSenders()) {
        watch.sample(TopicTraits<ugv_msgs::PeerStatus>::kDefaultTopic, r.sample.header().generation_slot(),
                     r.sample.header().run_id(), now);
        watch.peerStatus(r.sample.role().to_string(), participantText(r.sender), stateName(r.sample.state()),
                         r.sample.header().generation_slot(), now);
      }
    }
    if (now >= next_print) {
      const RunSnapshot snapshot = watch.snapshot(now);
      std::fputs(formatSnapshot(snapshot).c_str(), stdout);
      if (foxglove) std::fputs(foxglove->summary().c_str(), stdout);
      std::fflush(stdout);
      if (options.once) {
        if (snapshot.heard()) return 0;
        spdlog::error("nothing heard in DDS domain {} within {} s (profile {}): is a run going on there?",
                      options.domain, options.listen_s, dds.profile_file);
        return 1;
      }
      std::fputs("\n", stdout);
      next_print += 1'000'000'000;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (foxglove) {
    std::fputs(foxglove->summary().c_str(), stdout);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace
}  // namespace ugv

int main(int argc, char** argv) {
  CLI::App app{"Live inspection of a distributed UGV run: roles, topic rates and ages, slot, tracking error"};
  ugv::Options options;
  app.add_option("--domain", options.domain, "DDS domain of the run, 0..232")->check(CLI::Range(0, 232))->required();
  app.add_option("--profile", options.profile,
                 "Fast DDS XML profiles file; looked up in the working directory, then in the source tree")
      ->capture_default_str();
  app.add_option("--profile-name", options.profile_name, "Participant profile in that file (default: the first)");
  app.add_option("--config", options.config_files,
                 "The run's scenario (repeat to layer files; a run folder's config.yaml works): enables the "
                 "tracking error")
      ->expected(1)
      ->take_all();
  app.add_option("--secure", options.secure_dir,
                 "DDS-Security: join a secure run with the read-only monitor identity of a "
                 "deploy/security/make_pki.sh folder");
  app.add_flag("--once", options.once, "Listen --listen-s seconds, print one snapshot, exit (1 if nothing heard)");
  app.add_option("--listen-s", options.listen_s, "How long --once listens, s")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  std::string foxglove;
  CLI::Option* foxglove_option =
      app.add_option("--foxglove", foxglove,
                     "Serve the run to Foxglove (WebSocket protocol foxglove.websocket.v1) on [HOST:]PORT; "
                     "without a value 127.0.0.1:8765")
          ->expected(0, 1);
  app.add_option("--foxglove-buffer-kb", options.foxglove_buffer_kb,
                 "--foxglove: bytes queued to one client (KiB) beyond which the messages that come are dropped for it")
      ->check(CLI::Range(16, 1 << 20))
      ->capture_default_str();
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::from_str(log_level));
  if (foxglove_option->count() > 0) {
    options.foxglove = foxglove.empty() ? ugv::HostPort{} : ugv::parseHostPort(foxglove);
    if (!options.foxglove) {
      spdlog::error("--foxglove: expected [HOST:]PORT (an IPv4 address, a port 0..65535), got '{}'", foxglove);
      return ugv::kConfigErrorExitCode;
    }
  }
  std::signal(SIGINT, ugv::requestStop);
  std::signal(SIGTERM, ugv::requestStop);
  try {
    return ugv::monitor(options);
  } catch (const std::exception& e) {
    spdlog::error("monitor failed: {}", e.what());
    return 1;
  }
}
