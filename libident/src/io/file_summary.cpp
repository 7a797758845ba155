#include "axo/ident/io/file_summary.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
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

/// "%.*f" of v.
std::string fixed_text(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

FileSummary summary(const std::string& path, const std::string& kind, std::string text,
                    nlohmann::json figures) {
  nlohmann::json j = {{"file", path}, {"kind", kind}, {"summary", text}, {"figures", figures}};
  return {std::move(text), std::move(j)};
}

nlohmann::json series_json(const SeriesStats& s) {
  return {{"min", s.min}, {"max", s.max}, {"step", s.quantum}};
}

}  // namespace

FileSummary describe_file(const std::string& path, AngleUnitChoice unit) {
  const std::string head = first_line(path);
  const std::string name = fs::path(path).filename().string();
  // An empty JSON file is named as what its name says it is, not as a motor log missing its
  // header (the reader every other kind falls back to).
  std::error_code ec;
  const auto ends_with = [&](const std::string& tail) {
    return name.size() >= tail.size() &&
           name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (ends_with(".json") && fs::is_regular_file(path, ec) && fs::file_size(path, ec) == 0)
    throw InputError(path, 0,
                     std::string("empty file: ") +
                         (ends_with(".pack.json") ? "a parameter pack"
                                                  : "a JSON file (a pack or a session manifest)") +
                         " holds one JSON object (docs/reference/formats.md#packs)");
  // Other empty files: read by the reader their name says (the lab's names), which says what the
  // file should begin with.
  if (fs::is_regular_file(path, ec) && fs::file_size(path, ec) == 0) {
    if (name.find("kincom") != std::string::npos) (void)read_kincom_export(path);
    if (name.find("_emg") != std::string::npos) (void)read_myo_emg(path);
    if (name.find("_imu") != std::string::npos) (void)read_myo_imu(path);
  }
  if (head.rfind(kInputLogColumns[0], 0) == 0 || name.rfind("input_", 0) == 0) {
    const InputLog l = read_input_log(path);
    nlohmann::json ch = nlohmann::json::array();
    for (int c = 0; c < 2; ++c) {
      std::size_t on = 0;
      double pwm_max = 0;
      for (const auto& row : l.command) {
        on += row[c].enabled ? 1 : 0;
        pwm_max = std::max(pwm_max, row[c].pwm);
      }
      ch.push_back({{"enabled_rows", on}, {"pwm_max", pwm_max}});
    }
    return summary(path, "input log", summarize(l), {{"rows", l.size()}, {"channels", ch}});
  }
  if (head.find(kMyoEmgColumns[1]) != std::string::npos) {
    const MyoEmgLog l = read_myo_emg(path);
    const double span = l.time_s.back() - l.time_s.front();
    const double rate = span > 0 ? static_cast<double>(l.size() - 1) / span : 0.0;
    return summary(path, "Myo EMG",
                   name + ": Myo EMG, " + std::to_string(l.size()) + " samples over " +
                       fixed_text(span, 2) + " s (" + fixed_text(rate, 2) + " Hz effective)",
                   {{"samples", l.size()}, {"duration_s", span}, {"effective_rate_Hz", rate}});
  }
  if (head.find(kMyoImuColumns[1]) != std::string::npos &&
      head.find(kMyoImuColumns[6]) != std::string::npos) {
    const MyoImuLog l = read_myo_imu(path);
    const double span = l.time_s.back() - l.time_s.front();
    return summary(path, "Myo IMU",
                   name + ": Myo IMU, " + std::to_string(l.size()) + " samples over " +
                       fixed_text(span, 2) + " s",
                   {{"samples", l.size()}, {"duration_s", span}});
  }
  // Any version of the export goes to its reader, which names the version it expects.
  const std::string kincom(kKinComFirstLine);
  if (head.rfind(kincom.substr(0, kincom.rfind(' ')), 0) == 0) {
    const KinComExport k = read_kincom_export(path);
    return summary(path, "Kin-Com export",
                   name + ": Kin-Com " + to_string(k.exercise) + ", " + std::to_string(k.size()) +
                       " samples at " + format_number(k.sample_rate_Hz) + " Hz (" +
                       format_number(k.duration_s()) + " s), lever arm " +
                       format_number(k.lever_arm_m) + " m",
                   {{"exercise", to_string(k.exercise)},
                    {"samples", k.size()},
                    {"sample_rate_Hz", k.sample_rate_Hz},
                    {"duration_s", k.duration_s()},
                    {"lever_arm_m", k.lever_arm_m}});
  }
  const bool thesis_controller =
      head.rfind("S,", 0) == 0 || head.rfind("$,", 0) == 0 ||
      (!head.empty() && std::isdigit(static_cast<unsigned char>(head[0])) &&
       std::count(head.begin(), head.end(), ',') == 18);
  const std::string arm_log(arm::kArmLogMagic);
  if (thesis_controller || head.rfind(arm_log.substr(0, arm_log.rfind(' ')), 0) == 0) {
    const ControllerLog c = read_controller_log(path);
    const double span = c.time_s.back() - c.time_s.front();
    const bool axo_arm = c.format == ControllerLogFormat::axo_arm;
    return summary(
        path, "controller log",
        name + ": controller log (" +
            (axo_arm ? "axo-arm" : "thesis, docs/reference/formats.md#controller-logs") + "), " +
            std::to_string(c.size()) + " rows over " + fixed_text(span, 2) + " s",
        {{"format", axo_arm ? "axo-arm" : "thesis"}, {"rows", c.size()}, {"duration_s", span}});
  }
  if (!head.empty() && head[0] == '{') {
    const std::string text = read_text_file(path);
    if (text.find(std::string("\"") + kSessionManifestFormat + "\"") != std::string::npos) {
      const SessionManifest m = read_session_manifest(path);
      return summary(path, "session manifest",
                     name + ": session of subject " + m.subject + ", " +
                         std::to_string(m.exercises.size()) + " exercises, " +
                         std::to_string(m.bands.size()) + " band(s)",
                     {{"subject", m.subject},
                      {"exercises", m.exercises.size()},
                      {"bands", m.bands.size()},
                      {"lever_arm_m", m.lever_arm_m}});
    }
    const auto pack = read_pack_file(path);
    const models::PackEnvelope e = models::read_envelope(pack);
    const std::string tool = e.tool.name.empty() ? "?" : e.tool.name;
    return summary(path, "pack",
                   name + ": " + models::to_string(e.kind) + " pack from " + tool + ", created " +
                       (e.created.empty() ? "?" : e.created) + ", checksum ok",
                   {{"pack_kind", models::to_string(e.kind)},
                    {"tool", tool},
                    {"created", e.created},
                    {"checksum", e.checksum},
                    {"checksum_ok", true}});
  }
  const MotorLog l = read_motor_log(path, unit);
  const MotorLogStats st = motor_log_stats(l);
  return summary(
      path, "motor log", summarize(l),
      {{"rows", st.rows},
       {"duration_s", st.duration_s},
       {"rate_Hz", st.duration_s > 0 ? static_cast<double>(st.rows - 1) / st.duration_s : 0.0},
       {"interval_s",
        {{"min", st.min_interval_s}, {"median", st.median_interval_s}, {"max", st.max_interval_s}}},
       {"angle_unit", to_string(l.angle_unit)},
       {"angle_unit_detected", l.angle_unit_detected},
       {"angle_joint_rad", series_json(st.angle_joint_rad)},
       {"velocity_motor_rad_s", series_json(st.velocity_motor_rad_s)},
       {"current_A", series_json(st.current_A)},
       {"unconnected", looks_unconnected(l)}});
}

std::string summarize_file(const std::string& path, AngleUnitChoice unit) {
  return describe_file(path, unit).text;
}

}  // namespace axo::ident
