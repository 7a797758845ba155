#include "axo/ident/controller_log.hpp"

#include "axo/ident/numeric_csv.hpp"
#include "axo/ident/value_checks.hpp"

namespace axo::ident {

ControllerLog read_controller_log(const std::string& path) {
  std::vector<std::string> cols{"time_ms"};
  for (const char* j : {"shoulder", "elbow"})
    for (const char* f :
         {"id", "theta_d", "dtheta_d", "int_e", "theta", "dtheta", "i", "pwm", "dir"})
      cols.push_back(std::string(j) + "." + f);
  NumericCsvOptions opt;
  opt.header = false;
  opt.row_tag = "S";
  const NumericTable t = read_numeric_csv(path, cols, opt);
  ControllerLog log;
  log.path = path;
  log.line = t.line;
  std::vector<double> time_ms = t.column(0);
  check_whole_milliseconds(path, t.line, time_ms, cols[0]);
  check_strictly_increasing(path, t.line, time_ms, cols[0], "ms");
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const long line = t.line[r];
    log.time_s.push_back(time_ms[r] * 1e-3);
    std::array<ControllerJointSample, 2> s;
    for (std::size_t j = 0; j < 2; ++j) {
      const std::size_t b = 1 + 9 * j;
      s[j].id = check_integer(path, line, cols[b], t.at(r, b), 0, 255);
      for (std::size_t k = 1; k <= 6; ++k)
        check_integer(path, line, cols[b + k], t.at(r, b + k), -1000000, 1000000);
      s[j].theta_ref_rad = t.at(r, b + 1) / 100.0;
      s[j].dtheta_ref_rad_s = t.at(r, b + 2) / 100.0;
      s[j].integral_error_rad_s = t.at(r, b + 3) / 100.0;
      s[j].theta_rad = t.at(r, b + 4) / 100.0;
      s[j].dtheta_rad_s = t.at(r, b + 5) / 100.0;
      s[j].current_A = t.at(r, b + 6) / 100.0;
      check_range(path, line, cols[b + 7], t.at(r, b + 7), 0.0, 255.0, "(8-bit PWM)");
      s[j].pwm = t.at(r, b + 7);
      s[j].dir = check_integer(path, line, cols[b + 8], t.at(r, b + 8), 0, 1);
    }
    log.joint.push_back(s);
  }
  return log;
}

}  // namespace axo::ident
