#include "axo/ident/io/input_log.hpp"

#include <algorithm>
#include <cmath>

#include "axo/ident/io/number_text.hpp"
#include "axo/ident/io/numeric_csv.hpp"
#include "axo/ident/io/value_checks.hpp"

namespace axo::ident {

InputLog read_input_log(const std::string& path) {
  const std::vector<std::string> cols{kInputLogColumns.begin(), kInputLogColumns.end()};
  const NumericTable t = read_numeric_csv(path, cols);
  InputLog log;
  log.path = path;
  log.line = t.line;
  log.command.reserve(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    std::array<DriverCommand, 2> row;
    for (std::size_t ch = 0; ch < 2; ++ch) {
      const long line = t.line[r];
      row[ch].enabled = check_integer(path, line, cols[3 * ch], t.at(r, 3 * ch), 0, 1) == 1;
      row[ch].positive =
          check_integer(path, line, cols[3 * ch + 1], t.at(r, 3 * ch + 1), 0, 1) == 1;
      check_range(path, line, cols[3 * ch + 2], t.at(r, 3 * ch + 2), 0.0, 255.0, "(8-bit PWM)");
      row[ch].pwm = t.at(r, 3 * ch + 2);
    }
    log.command.push_back(row);
  }
  return log;
}

double current_reference_A(const DriverCommand& c, const CurrentCommandMapping& m) {
  if (!c.enabled || c.pwm < 25.0) return 0.0;
  const double magnitude = m.offset_A + m.gain_A * (c.pwm - 25.0) / 205.0;
  return c.positive ? magnitude : -magnitude;
}

DriverCommand encode_current_reference(double current_A, const CurrentCommandMapping& m) {
  DriverCommand c;
  c.enabled = true;
  c.positive = current_A >= 0.0;
  const double magnitude = std::abs(current_A);
  const double pwm = 25.0 + 205.0 * (magnitude - m.offset_A) / m.gain_A;
  c.pwm = std::clamp(std::round(pwm), 25.0, 230.0);
  return c;
}

std::string input_log_text(const std::vector<std::array<DriverCommand, 2>>& rows) {
  std::string out = csv_header(kInputLogColumns);
  for (const auto& r : rows) {
    for (int ch = 0; ch < 2; ++ch) {
      out += r[ch].enabled ? "1," : "0,";
      out += r[ch].positive ? "1.0," : "0.0,";
      out += shortest(r[ch].pwm);
      out += ch == 0 ? ',' : '\n';
    }
  }
  return out;
}

}  // namespace axo::ident
