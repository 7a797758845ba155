// Content checks shared by the readers: clocks that must move forward, values that must be whole,
// values that must lie in a plausible range. Each throws an InputError naming file, line, column.
#pragma once

#include <string>
#include <vector>

namespace axo::ident {

/// Each time strictly after the previous one (a repeat is a damaged log, so is a step back).
void check_strictly_increasing(const std::string& path, const std::vector<long>& line,
                               const std::vector<double>& t, const std::string& column,
                               const std::string& unit);

/// Each time at or after the previous one (Myo EMG: two samples of a packet share a time).
void check_non_decreasing(const std::string& path, const std::vector<long>& line,
                          const std::vector<double>& t, const std::string& column,
                          const std::string& unit);

void check_whole_milliseconds(const std::string& path, const std::vector<long>& line,
                              const std::vector<double>& t_ms, const std::string& column);

void check_range(const std::string& path, long line, const std::string& column, double value,
                 double lo, double hi, const std::string& unit);

/// An integer in [lo, hi] (int8 EMG samples, enable flags).
int check_integer(const std::string& path, long line, const std::string& column, double value,
                  int lo, int hi);

/// Formats a number for a message: shortest round-trip form.
std::string format_number(double v);

}  // namespace axo::ident
