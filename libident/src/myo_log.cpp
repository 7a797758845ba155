#include "axo/ident/myo_log.hpp"

#include <numbers>

#include "axo/ident/numeric_csv.hpp"
#include "axo/ident/value_checks.hpp"

namespace axo::ident {

namespace {
// Plausible PC clock: after 2001-09-09 and before 2286 (seconds since the epoch).
constexpr double kMinEpoch_s = 1e9;
constexpr double kMaxEpoch_s = 1e10;
}  // namespace

MyoEmgLog read_myo_emg(const std::string& path) {
  const std::vector<std::string> cols{"time", "pod1", "pod2", "pod3", "pod4",
                                      "pod5", "pod6", "pod7", "pod8"};
  const NumericTable t = read_numeric_csv(path, cols);
  MyoEmgLog log;
  log.path = path;
  log.line = t.line;
  log.time_s = t.column(0);
  for (std::size_t r = 0; r < t.rows(); ++r)
    check_range(path, t.line[r], "time", log.time_s[r], kMinEpoch_s, kMaxEpoch_s,
                "s since the epoch");
  check_non_decreasing(path, t.line, log.time_s, "time", "s");
  log.pod.reserve(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    std::array<int, 8> s{};
    for (std::size_t p = 0; p < 8; ++p)
      s[p] = check_integer(path, t.line[r], cols[p + 1], t.at(r, p + 1), -128, 127);
    log.pod.push_back(s);
  }
  return log;
}

MyoImuLog read_myo_imu(const std::string& path) {
  const std::vector<std::string> cols{"time", "ax", "ay", "az", "gx", "gy", "gz"};
  const NumericTable t = read_numeric_csv(path, cols);
  MyoImuLog log;
  log.path = path;
  log.line = t.line;
  log.time_s = t.column(0);
  for (std::size_t r = 0; r < t.rows(); ++r)
    check_range(path, t.line[r], "time", log.time_s[r], kMinEpoch_s, kMaxEpoch_s,
                "s since the epoch");
  check_strictly_increasing(path, t.line, log.time_s, "time", "s");
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    std::array<double, 3> a{}, g{};
    for (std::size_t k = 0; k < 3; ++k) {
      check_range(path, t.line[r], cols[1 + k], t.at(r, 1 + k), -16.0, 16.0, "g");
      check_range(path, t.line[r], cols[4 + k], t.at(r, 4 + k), -2000.0, 2000.0, "deg/s");
      a[k] = t.at(r, 1 + k) * kStandardGravity_m_s2;
      g[k] = t.at(r, 4 + k) * kDegToRad;
    }
    log.accel_m_s2.push_back(a);
    log.gyro_rad_s.push_back(g);
  }
  return log;
}

}  // namespace axo::ident
