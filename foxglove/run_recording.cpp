#include "foxglove/run_recording.hpp"

#include <filesystem>
#include <map>

namespace ugv {

RunRecording::RunRecording(const std::string& directory, double ts_s)
    : ts_s_(ts_s), writer_((std::filesystem::path(directory) / kFile).string()) {
  std::map<std::string, std::uint16_t> schemas;  // channels of one schema share its record
  for (const ChannelSpec& spec : foxgloveChannels()) {
    auto [schema, added] = schemas.emplace(spec.schema_name, 0);
    if (added) schema->second = writer_.addSchema(spec.schema_name, kSchemaEncoding, spec.schema);
    channel_ids_.push_back(writer_.addChannel(schema->second, spec.topic, kMessageEncoding));
  }
}

}  // namespace ugv
