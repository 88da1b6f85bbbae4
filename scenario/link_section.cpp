// The channel.<link> sections of a scenario (docs/configuration.md,
// "Scenario keys", channel.*).
#include "scenario/link_section.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace ugv {

namespace {

GilbertElliottOptions readGilbertElliott(const YamlSection& s, GilbertElliottOptions chain) {
  const Range probability = Range::between(0.0, 1.0);
  chain.p_good_to_bad = s.number("p_good_to_bad", chain.p_good_to_bad, probability);
  chain.p_bad_to_good = s.number("p_bad_to_good", chain.p_bad_to_good, probability);
  chain.loss_good = s.number("loss_good", chain.loss_good, probability);
  chain.loss_bad = s.number("loss_bad", chain.loss_bad, probability);
  if (!(chain.p_good_to_bad + chain.p_bad_to_good > 0.0)) {
    throw s.error("p_bad_to_good", "expected p_good_to_bad + p_bad_to_good > 0 (a chain that can change state)");
  }
  s.finish();
  return chain;
}

/// The trace of `trace_file`, a path relative to the file that set it; the
/// expanded configuration records the path as resolved.
std::vector<PacketTraceRow> readTrace(const YamlSection& s) {
  if (!s.has("trace_file")) throw s.error("trace_file", "is required with loss_model trace: expected a CSV file");
  const std::filesystem::path given = s.text("trace_file", "");
  const std::string folder = s.originOf("trace_file").folder;
  const std::filesystem::path path =
      std::filesystem::absolute(given.is_relative() && !folder.empty() ? std::filesystem::path(folder) / given : given)
          .lexically_normal();
  s.record("trace_file", path.string());
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string(), s.keyPath("trace_file"), "cannot open the trace file");
  try {
    return parsePacketTrace(in);
  } catch (const PacketTraceError& e) {
    throw ConfigError(path.string(), s.keyPath("trace_file"), e.what());
  }
}

}  // namespace

LinkOptions readLink(const YamlSection& s, LinkOptions link, double ts_s) {
  link.snr_db = s.number("snr_db", link.snr_db, Range::between(-50.0, 300.0));
  const double delay_ms = s.number("max_delay_ms", link.max_delay_slots * ts_s * 1e3,
                                   Range::between(0.0, 10000.0));
  const double slots = delay_ms / (ts_s * 1e3);
  if (std::abs(slots - std::round(slots)) > 1e-9) {
    throw s.error("max_delay_ms", "expected a whole number of slots (a multiple of ts_ms = " +
                                      std::to_string(ts_s * 1e3) + "), got " + std::to_string(delay_ms));
  }
  link.max_delay_slots = static_cast<int>(std::lround(slots));
  link.block_length = static_cast<int>(s.integer("block_length", link.block_length, 1, 1000000));
  link.code_rate = s.number("code_rate", link.code_rate, Range::positive());
  link.loss_model =
      *parseLossModel(s.choice("loss_model", "paper", {"paper", "outage", "gilbert_elliott", "trace"}));
  link.gilbert_elliott = readGilbertElliott(s.section("gilbert_elliott"), link.gilbert_elliott);
  const YamlSection fading = s.section("fading");
  link.fading_doppler_hz = fading.number("doppler_hz", link.fading_doppler_hz, Range::between(0.0, 1e6));
  fading.finish();
  link.block_period_s = ts_s;
  if (link.loss_model == LossModel::kTrace) {
    link.trace = readTrace(s);
    // The trace's delays are the link's: tau_max covers the longest.
    for (const PacketTraceRow& row : link.trace) link.max_delay_slots = std::max(link.max_delay_slots, row.delay_slots);
  } else if (s.has("trace_file")) {
    throw s.error("trace_file", "is only read with loss_model trace");
  }
  s.finish();
  return link;
}

}  // namespace ugv
