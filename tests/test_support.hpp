// Helpers shared by the tests: where ../shared lives, reading golden-vector CSVs by column name.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "axo/ident/io/numeric_csv.hpp"

namespace axo::test {

/// The shared folder (spec, vectors, real logs): the CMake cache variable AXO_SHARED_DIR.
inline std::filesystem::path shared_dir() { return AXO_TEST_SHARED_DIR; }
inline std::filesystem::path source_dir() { return AXO_TEST_SOURCE_DIR; }

/// Skips the calling test, saying why, when a file under ../shared is absent.
#define AXO_REQUIRE_SHARED(rel)                                                \
  do {                                                                         \
    if (!std::filesystem::exists(::axo::test::shared_dir() / (rel)))           \
      GTEST_SKIP() << "needs " << (::axo::test::shared_dir() / (rel)).string() \
                   << " (the shared reference data is not on this machine)";   \
  } while (0)

/// Reads a CSV whose header names its columns, by name.
inline std::map<std::string, std::vector<double>> read_columns(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string header;
  std::getline(in, header);
  if (!header.empty() && header.back() == '\r') header.pop_back();
  std::vector<std::string> names;
  std::size_t start = 0;
  for (;;) {
    const auto comma = header.find(',', start);
    names.push_back(header.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  const auto t = axo::ident::read_numeric_csv(p.string(), names);
  std::map<std::string, std::vector<double>> out;
  for (std::size_t c = 0; c < names.size(); ++c) out[names[c]] = t.column(c);
  return out;
}

inline nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

/// |a - b| <= tol * max(1, |b|): relative for large values, absolute near zero.
inline ::testing::AssertionResult near_rel(double a, double b, double tol) {
  const double scale = std::max(1.0, std::abs(b));
  if (std::abs(a - b) <= tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << a << " vs " << b << " (diff " << a - b << ", tol " << tol * scale << ")";
}

}  // namespace axo::test
