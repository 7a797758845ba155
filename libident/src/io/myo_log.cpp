#include "axo/ident/io/myo_log.hpp"

#include <numbers>

#include "axo/ident/io/number_text.hpp"
#include "axo/ident/io/numeric_csv.hpp"
#include "axo/ident/io/value_checks.hpp"

namespace axo::ident {

namespace {
// Plausible PC clock: after 2001-09-09 and before 2286 (seconds since the epoch).
constexpr double kMinEpoch_s = 1e9;
constexpr double kMaxEpoch_s = 1e10;
}  // namespace

MyoEmgLog read_myo_emg(const std::string& path) {
  // Streamed row by row (memory: what the log keeps, 48 bytes a row, whatever the file's size).
  const std::vector<std::string> cols{kMyoEmgColumns.begin(), kMyoEmgColumns.end()};
  MyoEmgLog log;
  log.path = path;
  const std::size_t rows = estimated_line_count(path);
  log.line.reserve(rows);
  log.time_s.reserve(rows);
  log.pod.reserve(rows);
  for_each_numeric_row(path, cols, {}, [&](long line, const double* v) {
    check_range(path, line, "time", v[0], kMinEpoch_s, kMaxEpoch_s, "s since the epoch");
    std::array<int, 8> s{};
    for (std::size_t p = 0; p < 8; ++p)
      s[p] = check_integer(path, line, cols[p + 1], v[p + 1], -128, 127);
    log.line.push_back(line);
    log.time_s.push_back(v[0]);
    log.pod.push_back(s);
  });
  check_non_decreasing(path, log.line, log.time_s, "time", "s");
  return log;
}

MyoImuLog read_myo_imu(const std::string& path) {
  const std::vector<std::string> cols{kMyoImuColumns.begin(), kMyoImuColumns.end()};
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  MyoImuLog log;
  log.path = path;
  const std::size_t rows = estimated_line_count(path);
  log.line.reserve(rows);
  log.time_s.reserve(rows);
  log.accel_m_s2.reserve(rows);
  log.gyro_rad_s.reserve(rows);
  for_each_numeric_row(path, cols, {}, [&](long line, const double* v) {
    check_range(path, line, "time", v[0], kMinEpoch_s, kMaxEpoch_s, "s since the epoch");
    std::array<double, 3> a{}, g{};
    for (std::size_t k = 0; k < 3; ++k) {
      check_range(path, line, cols[1 + k], v[1 + k], -16.0, 16.0, "g");
      check_range(path, line, cols[4 + k], v[4 + k], -2000.0, 2000.0, "deg/s");
      a[k] = v[1 + k] * kStandardGravity_m_s2;
      g[k] = v[4 + k] * kDegToRad;
    }
    log.line.push_back(line);
    log.time_s.push_back(v[0]);
    log.accel_m_s2.push_back(a);
    log.gyro_rad_s.push_back(g);
  });
  check_strictly_increasing(path, log.line, log.time_s, "time", "s");
  return log;
}

std::string myo_emg_text(const std::vector<double>& time_s,
                         const std::vector<std::array<int, 8>>& pods) {
  std::string out = csv_header(kMyoEmgColumns);
  for (std::size_t s = 0; s < time_s.size(); ++s) {
    out += fixed(time_s[s], 6);
    for (int p : pods[s]) out += "," + std::to_string(p);
    out += "\n";
  }
  return out;
}

std::string myo_imu_text(const MyoImuRows& r) {
  std::string out = csv_header(kMyoImuColumns);
  for (std::size_t s = 0; s < r.time_s.size(); ++s) {
    out += fixed(r.time_s[s], 6);
    for (double a : r.accel_g[s]) out += "," + fixed(a, 4);
    for (double g : r.gyro_deg_s[s]) out += "," + fixed(g, 2);
    out += "\n";
  }
  return out;
}

}  // namespace axo::ident
