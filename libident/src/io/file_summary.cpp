#include "axo/ident/io/file_summary.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "axo/arm/arm_log_format.hpp"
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

namespace axo::ident {

namespace fs = std::filesystem;

namespace {

std::string first_line(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

}  // namespace

std::string summarize_file(const std::string& path, AngleUnitChoice unit) {
  const std::string head = first_line(path);
  const std::string name = fs::path(path).filename().string();
  if (head.rfind(kInputLogColumns[0], 0) == 0 || name.rfind("input_", 0) == 0)
    return summarize(read_input_log(path));
  if (head.find(kMyoEmgColumns[1]) != std::string::npos) {
    const MyoEmgLog l = read_myo_emg(path);
    const double span = l.time_s.back() - l.time_s.front();
    return name + ": Myo EMG, " + std::to_string(l.size()) + " samples over " +
           format_number(span) + " s (" +
           format_number(span > 0 ? static_cast<double>(l.size() - 1) / span : 0.0) +
           " Hz effective)";
  }
  if (head.find(kMyoImuColumns[1]) != std::string::npos &&
      head.find(kMyoImuColumns[6]) != std::string::npos) {
    const MyoImuLog l = read_myo_imu(path);
    return name + ": Myo IMU, " + std::to_string(l.size()) + " samples over " +
           format_number(l.time_s.back() - l.time_s.front()) + " s";
  }
  // Any version of the export goes to its reader, which names the version it expects.
  const std::string kincom(kKinComFirstLine);
  if (head.rfind(kincom.substr(0, kincom.rfind(' ')), 0) == 0) {
    const KinComExport k = read_kincom_export(path);
    return name + ": Kin-Com " + to_string(k.exercise) + ", " + std::to_string(k.size()) +
           " samples at " + format_number(k.sample_rate_Hz) + " Hz (" +
           format_number(k.duration_s()) + " s), lever arm " + format_number(k.lever_arm_m) + " m";
  }
  const bool thesis_controller =
      head.rfind("S,", 0) == 0 || head.rfind("$,", 0) == 0 ||
      (!head.empty() && std::isdigit(static_cast<unsigned char>(head[0])) &&
       std::count(head.begin(), head.end(), ',') == 18);
  const std::string arm_log(arm::kArmLogMagic);
  if (thesis_controller || head.rfind(arm_log.substr(0, arm_log.rfind(' ')), 0) == 0) {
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
    if (text.find(std::string("\"") + kSessionManifestFormat + "\"") != std::string::npos) {
      const SessionManifest m = read_session_manifest(path);
      return name + ": session of subject " + m.subject + ", " +
             std::to_string(m.exercises.size()) + " exercises, " + std::to_string(m.bands.size()) +
             " band(s)";
    }
    const auto pack = read_pack_file(path);
    const models::PackEnvelope e = models::read_envelope(pack);
    return name + ": " + models::to_string(e.kind) + " pack from " +
           (e.tool.name.empty() ? "?" : e.tool.name) + ", created " +
           (e.created.empty() ? "?" : e.created) + ", checksum ok";
  }
  return summarize(read_motor_log(path, unit));
}

}  // namespace axo::ident
