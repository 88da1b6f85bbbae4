// Command-line parsing shared by every executable (ugv_sim, ugv_merge and the
// four distributed processes), so that a mistake on any of them ends the same
// way: one line naming the program and what is wrong, and exit status 2
// (kConfigErrorExitCode), like a configuration error. CLI11's own exit codes
// (105 validation, 106 conversion, 109 extras, 114 unknown file, ...) are
// never passed on. --help prints the usage and ends with 0.
//
// Header-only: CLI11 is a header library, and every caller links it.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>
#include <string>

#include "scenario/config_error.hpp"

namespace ugv {

/// Parses argv into `app`. nullopt: go on with the run. Otherwise the
/// process should return the value: 0 after --help, kConfigErrorExitCode
/// after a bad argument (reported on stderr as one line).
inline std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    const std::string program = argc > 0 ? std::string(argv[0]) : app.get_name();
    std::fprintf(stderr, "%s: command-line error: %s (see --help)\n",
                 program.substr(program.find_last_of('/') + 1).c_str(), e.what());
    return kConfigErrorExitCode;
  }
  return std::nullopt;
}

}  // namespace ugv
