// axo-inspect: reads lab logs, session manifests and packs with the strict readers and prints a
// one-line summary of each (or the first problem, naming file and line).
#include <CLI/CLI.hpp>
#include <iostream>

#include "axo/ident/io/file_summary.hpp"
#include "axo/ident/io/motor_log.hpp"
#include "cli_conventions.hpp"

using namespace axo::ident;

int main(int argc, char** argv) {
  CLI::App app{
      "axo-inspect: reads AXO-arm lab logs (motor, input, controller, Myo EMG/IMU, Kin-Com), "
      "session manifests and parameter packs with the strict readers and prints one line per "
      "file: duration, rate and ranges, or the first problem with its file and line."};
  std::vector<std::string> files;
  std::string unit = "detect";
  app.add_option("files", files, "Files to read")->required()->check(CLI::ExistingFile);
  app.add_option("--angle-unit", unit, "Motor logs' angle unit: detect, degrees or radians")
      ->check(CLI::IsMember({"detect", "degrees", "radians"}))
      ->capture_default_str();
  app.footer(axo::cli::exit_codes_footer());
  if (const int code = axo::cli::parse(app, argc, argv); code >= 0) return code;
  int failures = 0;
  for (const auto& f : files) {
    try {
      std::cout << summarize_file(f, parse_angle_unit_choice(unit)) << "\n";
    } catch (const std::exception& e) {
      std::cerr << "axo-inspect: " << e.what() << "\n";
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}
