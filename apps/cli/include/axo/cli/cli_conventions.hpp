// What every axo command shares on its command line: the exit codes and their text in
// each --help, CLI11's parse errors mapped to the usage code, a word for an unknown subcommand,
// and count options whose refusal says what is allowed in words.
//
//   0    success (axo-validate: and every verdict passes)
//   1    bad input (a file, a field, a value) or a fit that failed
//   2    usage: an unknown option or command, a missing or malformed argument
//   3    axo-validate only: it ran, and a verdict fails (pooled or any record)
//   130  interrupted (Ctrl-C, SIGTERM): finished work is kept, no output written
//
// axo-arm keeps the codes of the on-arm program instead (its --help lists them).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "axo/cli/bash_completion.hpp"
#include "axo/models/pack/pack_checksum.hpp"
#include "axo_git_revision.h"

namespace axo::cli {

constexpr int kSuccess = 0;
constexpr int kBadInput = 1;
constexpr int kUsage = 2;
constexpr int kVerdictFails = 3;
constexpr int kInterrupted = 130;

/// The exit-code text of each --help; `validate` adds code 3.
/// `verdict`: what exit code 3 means for this tool ("" when it has none).
inline std::string exit_codes_footer(const std::string& verdict = "") {
  std::string s = "\nExit codes: 0 success; 1 bad input or a failed fit; 2 usage error; ";
  if (!verdict.empty()) s += "3 " + verdict + "; ";
  s += "130 interrupted (Ctrl-C or SIGTERM; finished work is kept, nothing half-written).";
  return s;
}

/// What --version prints: "axo-fit-motor 0.1.0 (git 66e0015abcde), packs: axo-pack version 1".
inline std::string version_text(const std::string& tool) {
  return tool + " " + AXO_VERSION + " (git " + AXO_GIT_REVISION +
         "), packs: " + models::kPackFormat + " version " + std::to_string(models::kPackVersion);
}

/// --version on `app`, printing version_text(tool).
inline void add_version_flag(CLI::App& app, const std::string& tool) {
  app.set_version_flag("--version", version_text(tool));
}

/// --json on `app`: the results as one JSON document on stdout instead of the console text (the
/// same figures as exact doubles, SI units in the key names); messages and progress stay on stderr.
inline CLI::Option* add_json_flag(CLI::App& app, bool& json) {
  return app.add_flag("--json", json,
                      "Print the results as one JSON document on stdout instead of the text (the "
                      "same figures, exact doubles, units in the key names); messages stay on "
                      "stderr");
}

/// What --json prints.
inline void print_json(const nlohmann::json& j) { std::printf("%s\n", j.dump(2).c_str()); }

/// A command's failure: "TOOL: MESSAGE" on stderr and, with --json, the same as a JSON document on
/// stdout, {"error": {"message": ..., "exit_code": ...}}, so that a script reading stdout sees
/// why. Returns `code`.
inline int report_failure(bool json, const char* tool, const std::string& message, int code) {
  std::fprintf(stderr, "%s: %s\n", tool, message.c_str());
  if (json) print_json({{"error", {{"message", message}, {"exit_code", code}}}});
  return code;
}

/// Parses argv into `app`. Returns -1 to go on, or the code to exit with: 0 after --help, 2 for
/// every usage error (CLI11's own codes are many; one is easier to script against). A first
/// argument that is neither an option nor one of the app's subcommands is named as an unknown
/// command (CLI11 would say only that a subcommand is required).
inline int parse(CLI::App& app, int argc, char** argv) {
  if (print_bash_completion_if_asked(app, argc, argv)) return kSuccess;
  const auto subs = app.get_subcommands([](CLI::App*) { return true; });
  if (!subs.empty() && argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const CLI::App* s : subs) {
      known = known || s->check_name(argv[1]);
      names += (names.empty() ? "" : ", ") + s->get_name();
    }
    if (!known) {
      std::string tool = argv[0];
      tool = tool.substr(tool.find_last_of('/') + 1);
      std::fprintf(stderr, "%s: unknown command '%s'; the commands are %s (see --help)\n",
                   tool.c_str(), argv[1], names.c_str());
      return kUsage;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kSuccess : kUsage;
  }
  return -1;
}

/// A whole count of at least `min` and at most `max`, refused in words ("--threads 0: must be a
/// whole number from 1 to 1024"), not with CLI11's range of doubles.
inline CLI::Validator count_from(long min, long max) {
  return CLI::Validator(
      [min, max](std::string& v) -> std::string {
        std::size_t used = 0;
        long n = 0;
        try {
          n = std::stol(v, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == v.size() && used > 0 && n >= min && n <= max) return "";
        return "'" + v + "': must be a whole number from " + std::to_string(min) + " to " +
               std::to_string(max);
      },
      "INT in [" + std::to_string(min) + " - " + std::to_string(max) + "]");
}

}  // namespace axo::cli
