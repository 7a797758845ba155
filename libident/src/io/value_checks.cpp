#include "axo/ident/io/value_checks.hpp"

#include <charconv>
#include <cmath>

#include "axo/ident/io/input_error.hpp"

namespace axo::ident {

std::string format_number(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

void check_strictly_increasing(const std::string& path, const std::vector<long>& line,
                               const std::vector<double>& t, const std::string& column,
                               const std::string& unit) {
  for (std::size_t r = 1; r < t.size(); ++r) {
    if (t[r] < t[r - 1])
      throw InputError(path, line[r],
                       "column '" + column + "': " + format_number(t[r]) + " " + unit +
                           " is before the previous row's " + format_number(t[r - 1]) + " " + unit +
                           " (time going backwards)");
    if (t[r] == t[r - 1])
      throw InputError(path, line[r],
                       "column '" + column + "': " + format_number(t[r]) + " " + unit +
                           " repeats the previous row's time");
  }
}

void check_non_decreasing(const std::string& path, const std::vector<long>& line,
                          const std::vector<double>& t, const std::string& column,
                          const std::string& unit) {
  for (std::size_t r = 1; r < t.size(); ++r)
    if (t[r] < t[r - 1])
      throw InputError(path, line[r],
                       "column '" + column + "': " + format_number(t[r]) + " " + unit +
                           " is before the previous row's " + format_number(t[r - 1]) + " " + unit +
                           " (time going backwards)");
}

void check_whole_milliseconds(const std::string& path, const std::vector<long>& line,
                              const std::vector<double>& t_ms, const std::string& column) {
  for (std::size_t r = 0; r < t_ms.size(); ++r)
    if (t_ms[r] != std::floor(t_ms[r]) || t_ms[r] < 0)
      throw InputError(path, line[r],
                       "column '" + column + "': " + format_number(t_ms[r]) +
                           " is not a whole, non-negative number of milliseconds");
}

void check_range(const std::string& path, long line, const std::string& column, double value,
                 double lo, double hi, const std::string& unit) {
  if (value < lo || value > hi)
    throw InputError(path, line,
                     "column '" + column + "': " + format_number(value) + " " + unit +
                         " is outside the plausible range [" + format_number(lo) + ", " +
                         format_number(hi) + "] " + unit);
}

int check_integer(const std::string& path, long line, const std::string& column, double value,
                  int lo, int hi) {
  if (value != std::floor(value))
    throw InputError(path, line,
                     "column '" + column + "': " + format_number(value) + " is not an integer");
  if (value < lo || value > hi)
    throw InputError(path, line,
                     "column '" + column + "': " + format_number(value) + " is outside [" +
                         std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(value);
}

}  // namespace axo::ident
