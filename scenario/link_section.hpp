// Reads one channel.<link> section: the paper's link parameters and the
// channel models beyond the paper (Gilbert-Elliott loss, correlated fading,
// a replayed trace).
#pragma once

#include "channel/link_emulator.hpp"
#include "scenario/yaml_section.hpp"

namespace ugv {

/// The link of section `s`, starting from `defaults`; `ts_s` is the slot
/// length (delays are whole slots; one fading block per slot). A relative
/// trace_file is resolved against the folder of the file that set it.
/// Throws ConfigError.
LinkOptions readLink(const YamlSection& s, LinkOptions defaults, double ts_s);

}  // namespace ugv
