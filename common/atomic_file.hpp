// Writing a whole file so that a reader sees either the old file or the new
// one, never half of it, even with several processes writing the same path.
#pragma once

#include <string>

namespace ugv {

/// Writes `text` to `path` via a temporary file unique to this process
/// (path.tmp.<pid>) and a rename; throws std::runtime_error naming the path
/// on failure.
void writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace ugv
