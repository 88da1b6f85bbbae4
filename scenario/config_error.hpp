// The one error type of configuration handling. Its message always names the
// file, the key (dotted path) and what was expected, so that every executable
// can print it verbatim and exit with status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace ugv {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& key, const std::string& expectation)
      : std::runtime_error(file + ": " + (key.empty() ? std::string("(document)") : "key '" + key + "'") +
                           ": " + expectation),
        file_(file), key_(key) {}

  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  std::string key_;
};

/// Process exit status for a configuration error.
inline constexpr int kConfigErrorExitCode = 2;

}  // namespace ugv
