// Helpers shared by every test suite, libmodels' own included (so nothing here depends on more than
// GoogleTest, nlohmann-json and the C++ library): where ../shared lives, skipping when it is
// absent, reading golden-vector CSVs by column name and JSON files, relative comparisons.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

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

/// Reads a numeric CSV whose header names its columns, by name (the golden vectors' layout: one
/// header line, then numbers; throws naming the file and line otherwise).
inline std::map<std::string, std::vector<double>> read_columns(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error(p.string() + ": cannot open");
  auto cells = [](std::string line) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> names = cells(line);
  std::map<std::string, std::vector<double>> out;
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> v = cells(line);
    if (v.size() != names.size())
      throw std::runtime_error(p.string() + ":" + std::to_string(row) + ": " +
                               std::to_string(v.size()) + " fields, expected " +
                               std::to_string(names.size()));
    for (std::size_t c = 0; c < names.size(); ++c) {
      std::size_t used = 0;
      const double x = std::stod(v[c], &used);
      if (used != v[c].size())
        throw std::runtime_error(p.string() + ":" + std::to_string(row) + ": '" + v[c] +
                                 "' is not a number");
      out[names[c]].push_back(x);
    }
  }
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
