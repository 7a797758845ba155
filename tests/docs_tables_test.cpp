// The documentation's tables of facts agree with the code (issue 18): the Hill parameters' names,
// units and calibration bounds in docs/reference/model.md are the ones the calibration uses (the
// built-in configuration) and the defaults of MuscleModelSetup. A change to either fails here.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "axo/ident/muscle_calibration.hpp"
#include "axo/models/hill_muscle.hpp"
#include "test_support.hpp"

namespace {

struct Row {
  std::string name, unit;
  double lower, upper;
};

/// The table after the "hill-bounds" marker of the model reference.
std::vector<Row> documented_bounds() {
  std::ifstream in(axo::test::source_dir() / "docs/reference/model.md");
  std::string line;
  bool after_marker = false;
  std::vector<Row> rows;
  const std::regex row(R"(^\| (\w+) \| (\S+) \| (-?[\d.]+) \| (-?[\d.]+) \|$)");
  while (std::getline(in, line)) {
    if (line.find("<!-- hill-bounds") != std::string::npos) after_marker = true;
    if (!after_marker) continue;
    std::smatch m;
    if (std::regex_match(line, m, row))
      rows.push_back({m[1], m[2], std::stod(m[3]), std::stod(m[4])});
    else if (!rows.empty() && line.rfind("|", 0) != 0)
      break;
  }
  return rows;
}

}  // namespace

TEST(DocsTables, HillBoundsAreTheCalibrationsOwn) {
  const auto rows = documented_bounds();
  ASSERT_EQ(rows.size(), axo::models::kHillParameterNames.size());
  const auto config = axo::ident::load_muscle_fit_config("2-muscle");  // configs/fit-muscle.json
  const axo::ident::MuscleModelSetup defaults;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].name, axo::models::kHillParameterNames[k]) << k;
    EXPECT_EQ(rows[k].lower, config.setup.lower[k]) << rows[k].name;
    EXPECT_EQ(rows[k].upper, config.setup.upper[k]) << rows[k].name;
    EXPECT_EQ(rows[k].lower, defaults.lower[k]) << rows[k].name;
    EXPECT_EQ(rows[k].upper, defaults.upper[k]) << rows[k].name;
    const std::string& n = rows[k].name;
    const std::string unit = n.size() > 3 && n.substr(n.size() - 3) == "_mm" ? "mm"
                             : n == "d"                                      ? "s"
                             : n == "F_CEmax"                                ? "N"
                                                                             : "–";
    EXPECT_EQ(rows[k].unit, unit) << n;
  }
}
