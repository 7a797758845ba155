#include "axo/ident/muscle/session_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/json_field_line.hpp"
#include "axo/ident/io/numeric_csv.hpp"

namespace axo::ident {

namespace {

template <class... A>
std::string text(const char* f, A... a) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, a...);
  return buf;
}

std::string file_name(const std::string& p) { return std::filesystem::path(p).filename().string(); }

}  // namespace

double gravity_turn_deg(const MyoImuLog& imu) {
  std::vector<std::array<double, 3>> u;
  std::array<double, 3> mean{0, 0, 0};
  for (const auto& a : imu.accel_m_s2) {
    const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (!(n > 0)) continue;
    u.push_back({a[0] / n, a[1] / n, a[2] / n});
    for (int k = 0; k < 3; ++k) mean[k] += u.back()[k];
  }
  const double m = std::sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]);
  if (u.empty() || !(m > 0)) return 0.0;
  std::vector<double> angle;
  for (const auto& v : u) {
    const double c = (v[0] * mean[0] + v[1] * mean[1] + v[2] * mean[2]) / m;
    angle.push_back(std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / std::numbers::pi);
  }
  const std::size_t at = static_cast<std::size_t>(0.95 * static_cast<double>(angle.size() - 1));
  std::nth_element(angle.begin(), angle.begin() + static_cast<long>(at), angle.end());
  return angle[at];
}

std::vector<std::string> check_session_recordings(
    const std::string& path, const SessionManifest& m,
    const std::vector<ExerciseRecording>& recordings) {
  const std::string manifest = read_text_file(path);
  std::vector<std::string> warnings;
  for (std::size_t i = 0; i < m.exercises.size() && i < recordings.size(); ++i) {
    const SessionExercise& e = m.exercises[i];
    const ExerciseRecording& r = recordings[i];
    const std::string where = "exercises[" + std::to_string(i) + "]";
    if (e.offset_s) {
      const long line = json_field_line(manifest, {"exercises", i, "offset_s"});
      const double last = r.emg_span_s - r.kincom_duration_s;
      if (*e.offset_s > last)
        throw InputError(path, line,
                         text("field '%s.offset_s': %.6g s puts the %.1f s Kin-Com record of '%s' "
                              "past the end of its EMG recording (%.1f s: the offset may be at "
                              "most %.1f s); set the Kin-Com's start after band 0's first EMG "
                              "sample, or null to find it by alignment",
                              where.c_str(), *e.offset_s, r.kincom_duration_s, e.name.c_str(),
                              r.emg_span_s, std::max(0.0, last)));
      if (*e.offset_s > kPlausibleOffsetS)
        warnings.push_back(
            text("%s:%ld: warning: exercise '%s' starts %.1f s after its EMG "
                 "(more than the %.0f s a lab usually leaves): check offset_s",
                 path.c_str(), line, e.name.c_str(), *e.offset_s, kPlausibleOffsetS));
    }
    if (std::abs(r.kincom_lever_arm_m - m.lever_arm_m) > kLeverArmToleranceM) {
      const std::string what = text(
          "the Kin-Com export %s of '%s' has a lever arm of %.4g m, the session's lever_arm_m is "
          "%.4g m",
          file_name(e.kincom_path).c_str(), e.name.c_str(), r.kincom_lever_arm_m, m.lever_arm_m);
      if (e.lever_arm_note.empty())
        throw InputError(path, json_field_line(manifest, {"lever_arm_m"}),
                         "field 'lever_arm_m': " + what +
                             " (the torque is force times this lever arm); correct the one that "
                             "is wrong, or give the exercise a lever_arm_note saying why they "
                             "differ");
      warnings.push_back(path + ": warning: " + what + " (" + e.lever_arm_note + ")");
    }
    const auto& g = r.gravity_turn_deg;
    if (g[0] && g[1] && *g[0] >= kGravityTurnDeg && *g[0] >= 3 * *g[1])
      throw InputError(
          path, json_field_line(manifest, {"exercises", i, "imu"}),
          text("field '%s.imu': in '%s' band 0's gravity turns %.0f deg and band 1's %.1f deg: "
               "band 0 moves with the elbow, so it is on the forearm, and the armbands look "
               "swapped (band 0 is the upper arm's, band 1 the forearm's); name each band's files "
               "under the band it was on",
               where.c_str(), e.name.c_str(), *g[0], *g[1]));
  }
  return warnings;
}

}  // namespace axo::ident
