// Reading a whole file at once, as text or bytes alike.
#pragma once

#include <optional>
#include <string>

namespace ugv {

/// The whole contents of `path`; nullopt if it cannot be opened.
std::optional<std::string> readFileText(const std::string& path);

}  // namespace ugv
