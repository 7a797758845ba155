// axo-inspect: reads lab logs, session manifests and packs with the strict readers and prints a
// one-line summary of each (or the first problem, naming file and line).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "axo/cli/cli_conventions.hpp"
#include "axo/ident/io/file_summary.hpp"
#include "axo/ident/io/motor_log.hpp"
#include "axo/ident/io/number_text.hpp"
#include "axo/ident/motor/log_screening.hpp"
#include "axo/ident/motor/motor_fit_config.hpp"
#include "axo/models/pack/motor_parameters.hpp"

using namespace axo::ident;

namespace {

bool is_motor_log(const std::string& path) {
  std::ifstream in(path);
  std::string head;
  std::getline(in, head);
  return head.rfind(csv_header(kMotorLogColumns).substr(0, 14), 0) == 0;
}

/// The files given, each folder replaced by the regular files in it, in name order.
std::vector<std::string> in_folders(const std::vector<std::string>& given) {
  std::vector<std::string> out;
  for (const auto& g : given) {
    std::error_code ec;
    if (!std::filesystem::is_directory(g, ec)) {
      out.push_back(g);
      continue;
    }
    std::vector<std::string> inside;
    for (const auto& e : std::filesystem::directory_iterator(g))
      if (e.is_regular_file()) inside.push_back(e.path().string());
    std::sort(inside.begin(), inside.end());
    out.insert(out.end(), inside.begin(), inside.end());
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "axo-inspect: reads AXO-arm lab logs (motor, input, controller, Myo EMG/IMU, Kin-Com), "
      "session manifests and parameter packs with the strict readers and prints one line per "
      "file: duration, rate and ranges, or the first problem with its file and line."};
  std::vector<std::string> files;
  std::string unit = "detect";
  app.add_option("files", files,
                 "Files or folders to read (a folder: every file in it, by name; every one is "
                 "reported: a missing one as missing, and the others still read)")
      ->required();
  app.add_option("--angle-unit", unit, "Motor logs' angle unit: detect, degrees or radians")
      ->check(CLI::IsMember({"detect", "degrees", "radians"}))
      ->capture_default_str();
  std::string joint;
  app.add_option("--joint", joint,
                 "Also screen each motor log as this joint's (shoulder or elbow): end stops, "
                 "stalls, the angle sensor's range, failed runs, too little excitation, clock "
                 "gaps, the velocity and "
                 "current zeros, as axo-fit-motor does before fitting")
      ->check(CLI::IsMember({"shoulder", "elbow"}));
  bool json = false;
  axo::cli::add_json_flag(app, json);
  app.footer(axo::cli::exit_codes_footer());
  axo::cli::add_version_flag(app, "axo-inspect");
  if (const int code = axo::cli::parse(app, argc, argv); code >= 0) return code;
  int failures = 0;
  nlohmann::json out = nlohmann::json::array();
  for (const auto& f : in_folders(files)) {
    try {
      if (std::error_code ec; !std::filesystem::exists(f, ec))
        throw std::runtime_error(f + ": missing (no such file)");
      FileSummary summary = describe_file(f, parse_angle_unit_choice(unit));
      if (!json) std::cout << summary.text << "\n";
      if (!joint.empty() && is_motor_log(f)) {
        const LogScreening s =
            screen_motor_log(read_motor_log(f, parse_angle_unit_choice(unit)),
                             axo::models::parse_joint_id(joint), load_motor_fit_config());
        if (json) {
          summary.json["screening"] = to_json(s);
          out.push_back(summary.json);
          continue;
        }
        const std::string text = screening_text(s);
        char zeros[160];
        std::snprintf(zeros, sizeof zeros, "  velocity zero %.4f rad/s (%s)", s.velocity_zero.rad_s,
                      s.velocity_zero.method.c_str());
        std::string line = zeros;
        if (s.current_zero.A) {
          std::snprintf(zeros, sizeof zeros, ", current zero %.4f A", *s.current_zero.A);
          line += zeros;
        }
        std::cout << line << (s.findings.empty() ? "; no findings\n" : "; findings:\n");
        std::cout << text;
      }
      if (json) out.push_back(summary.json);
    } catch (const std::exception& e) {
      std::cerr << "axo-inspect: " << e.what() << "\n";
      if (json) out.push_back({{"file", f}, {"error", e.what()}});
      ++failures;
    }
  }
  if (json) axo::cli::print_json(out);
  return failures == 0 ? 0 : 1;
}
