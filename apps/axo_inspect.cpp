// axo-inspect: reads lab logs, session manifests and packs with the strict readers and prints a
// one-line summary of each (or the first problem, naming file and line).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "axo/ident/io/controller_log.hpp"
#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/input_log.hpp"
#include "axo/ident/io/kincom_export.hpp"
#include "axo/ident/io/log_summary.hpp"
#include "axo/ident/io/motor_log.hpp"
#include "axo/ident/io/myo_log.hpp"
#include "axo/ident/io/numeric_csv.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/io/session_manifest.hpp"
#include "axo/ident/io/value_checks.hpp"
#include "cli_conventions.hpp"

namespace fs = std::filesystem;
using namespace axo::ident;

namespace {

std::string first_line(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

std::string inspect(const std::string& path, AngleUnitChoice unit) {
  const std::string head = first_line(path);
  const std::string name = fs::path(path).filename().string();
  if (head.rfind("on1", 0) == 0 || name.rfind("input_", 0) == 0)
    return summarize(read_input_log(path));
  if (head.find("pod1") != std::string::npos) {
    const MyoEmgLog l = read_myo_emg(path);
    const double span = l.time_s.back() - l.time_s.front();
    return name + ": Myo EMG, " + std::to_string(l.size()) + " samples over " +
           format_number(span) + " s (" +
           format_number(span > 0 ? static_cast<double>(l.size() - 1) / span : 0.0) +
           " Hz effective)";
  }
  if (head.find("ax") != std::string::npos && head.find("gz") != std::string::npos) {
    const MyoImuLog l = read_myo_imu(path);
    return name + ": Myo IMU, " + std::to_string(l.size()) + " samples over " +
           format_number(l.time_s.back() - l.time_s.front()) + " s";
  }
  if (head.rfind("# kincom-export", 0) == 0) {
    const KinComExport k = read_kincom_export(path);
    return name + ": Kin-Com " + to_string(k.exercise) + ", " + std::to_string(k.size()) +
           " samples at " + format_number(k.sample_rate_Hz) + " Hz (" +
           format_number(k.duration_s()) + " s), lever arm " + format_number(k.lever_arm_m) + " m";
  }
  const bool thesis_controller =
      head.rfind("S,", 0) == 0 || head.rfind("$,", 0) == 0 ||
      (!head.empty() && std::isdigit(static_cast<unsigned char>(head[0])) &&
       std::count(head.begin(), head.end(), ',') == 18);
  if (thesis_controller || head.rfind("# axo-arm-log", 0) == 0) {
    const ControllerLog c = read_controller_log(path);
    return name + ": controller log (" +
           (c.format == ControllerLogFormat::axo_arm
                ? "axo-arm"
                : "thesis, docs/reference/formats.md#controller-logs") +
           "), " + std::to_string(c.size()) + " rows over " +
           format_number(c.time_s.back() - c.time_s.front()) + " s";
  }
  if (!head.empty() && head[0] == '{') {
    const std::string text = read_text_file(path);
    if (text.find("\"axo-session\"") != std::string::npos) {
      const SessionManifest m = read_session_manifest(path);
      return name + ": session of subject " + m.subject + ", " +
             std::to_string(m.exercises.size()) + " exercises, " + std::to_string(m.bands.size()) +
             " band(s)";
    }
    const auto pack = read_pack_file(path);
    return name + ": " + pack.value("kind", "?") + " pack from " + pack["tool"].value("name", "?") +
           ", created " + pack.value("created", "?") + ", checksum ok";
  }
  return summarize(read_motor_log(path, unit));
}

}  // namespace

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
      std::cout << inspect(f, parse_angle_unit_choice(unit)) << "\n";
    } catch (const std::exception& e) {
      std::cerr << "axo-inspect: " << e.what() << "\n";
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}
