// Numbers as the lab's files print them: the shortest decimal that reads back as exactly the
// double (the real logger's Python side), or a fixed number of decimals (the Kin-Com and Myo
// exports). The writers beside each reader (motor_log.hpp, myo_log.hpp, ...) use them.
#pragma once

#include <array>
#include <cstddef>
#include <string>

namespace axo::ident {

/// Shortest decimal that reads back as exactly v ("1.0", not "1").
std::string shortest(double v);

/// v with exactly `decimals` decimals ("%.*f").
std::string fixed(double v, int decimals);

/// The shortest decimal of v without a trailing ".0" ("0.22", "100"): metadata values.
std::string fixed_trimmed(double v);

/// "a,b,c\n": a CSV header line from a format's column names.
template <std::size_t N>
std::string csv_header(const std::array<const char*, N>& columns) {
  std::string out;
  for (std::size_t k = 0; k < N; ++k) (out += k ? "," : "") += columns[k];
  return out + "\n";
}

}  // namespace axo::ident
