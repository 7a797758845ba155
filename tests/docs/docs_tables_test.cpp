// The documentation's tables of facts agree with the code: the Hill parameters' names,
// units and calibration bounds in docs/reference/model.md are the ones the calibration uses (the
// built-in configuration) and the defaults of MuscleModelSetup; the joint-motor parameters'
// ranges in docs/reference/formats.md are where the runtime's pack loader draws the line. A change
// to either side fails here.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "axo/ident/muscle/muscle_calibration.hpp"
#include "axo/models/hill_parameter_table.hpp"
#include "axo/models/pack/motor_parameter_table.hpp"
#include "axo/models/pack/pack_checksum.hpp"
#include "axo/runtime/arm_runtime_config.hpp"
#include "support/golden.hpp"

namespace {

/// The captured groups of each line of a docs page that matches `row`, between the first line
/// containing `from` and the next line containing `to`.
std::vector<std::vector<std::string>> table_rows(const std::string& page, const std::string& from,
                                                 const std::string& to, const std::regex& row) {
  std::ifstream in(axo::test::source_dir() / page);
  std::string line;
  bool inside = false;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    if (!inside) {
      inside = line.find(from) != std::string::npos;
      continue;
    }
    if (line.find(to) != std::string::npos) break;
    std::smatch m;
    if (std::regex_match(line, m, row)) rows.emplace_back(m.begin() + 1, m.end());
  }
  return rows;
}

struct Row {
  std::string name, unit;
  double lower, upper;
};

/// The calibration-bounds table of the model reference (after its "hill-bounds" marker).
std::vector<Row> documented_bounds() {
  std::vector<Row> rows;
  for (const auto& r : table_rows(
           "docs/reference/model.md", "<!-- hill-bounds",
           "Constraints:", std::regex(R"(^\| (\w+) \| (\S+) \| (-?[\d.]+) \| (-?[\d.]+) \|$)")))
    rows.push_back({r[0], r[1], std::stod(r[2]), std::stod(r[3])});
  return rows;
}

}  // namespace

TEST(DocsTables, HillBoundsAreTheCalibrationsOwn) {
  // The documented table, the code's one table, the configuration's effective bounds and the
  // calibration's defaults all agree.
  const auto rows = documented_bounds();
  ASSERT_EQ(rows.size(), axo::models::kHillParameterTable.size());
  const auto config = axo::ident::load_muscle_fit_config("2-muscle");  // configs/fit-muscle.json
  const axo::ident::MuscleModelSetup defaults;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& f = axo::models::kHillParameterTable[k];
    EXPECT_EQ(rows[k].name, f.name) << k;
    EXPECT_EQ(rows[k].unit, f.unit) << f.name;
    EXPECT_EQ(rows[k].lower, f.lower) << f.name;
    EXPECT_EQ(rows[k].upper, f.upper) << f.name;
    EXPECT_EQ(rows[k].lower, config.setup.lower[k]) << rows[k].name;
    EXPECT_EQ(rows[k].upper, config.setup.upper[k]) << rows[k].name;
    EXPECT_EQ(rows[k].lower, defaults.lower[k]) << rows[k].name;
    EXPECT_EQ(rows[k].upper, defaults.upper[k]) << rows[k].name;
  }
}

namespace {

struct RangeRow {
  std::string name;
  double lo, hi;
};

/// The "runtime range" column of the joint-motor parameter table in the formats reference.
std::vector<RangeRow> documented_joint_ranges() {
  std::vector<RangeRow> rows;
  for (const auto& r :
       table_rows("docs/reference/formats.md", "### joint-motor packs", "### arm packs",
                  std::regex(R"(^\| `(\w+)` \| [^|]* \| [^|]* \| ([-+\d.e]+)–([-+\d.e]+) \|$)")))
    rows.push_back({r[0], std::stod(r[1]), std::stod(r[2])});
  return rows;
}

}  // namespace

TEST(DocsTables, JointMotorFieldsAreTheCodecsTable) {
  // Every documented field of a joint-motor pack's parameters, its unit, meaning and range, is the
  // table the codec and the runtime's check read (motor_parameter_table.hpp), in its order.
  std::vector<std::vector<std::string>> rows =
      table_rows("docs/reference/formats.md", "### joint-motor packs", "### arm packs",
                 std::regex(R"(^\| `(\w+)` \|\s*([^|]*?)\s*\|\s*([^|]*?)\s*\|\s*([^|]*?)\s*\|$)"));
  ASSERT_FALSE(rows.empty());
  ASSERT_EQ(rows.front()[0], "joint");
  rows.erase(rows.begin());
  ASSERT_EQ(rows.size(), axo::models::kJointMotorParameterTable.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& f = axo::models::kJointMotorParameterTable[k];
    EXPECT_EQ(rows[k][0], f.name);
    EXPECT_EQ(rows[k][1], f.unit) << f.name;
    EXPECT_EQ(rows[k][2], f.description) << f.name;
    EXPECT_EQ(rows[k][3].empty(), !f.range_checked()) << f.name;
  }
}

TEST(DocsTables, JointMotorRangesAreTheRuntimesOwn) {
  // Each documented range is where the runtime's loader draws the line: a pack at either end of
  // it loads, a pack just outside is refused naming the field.
  const auto rows = documented_joint_ranges();
  ASSERT_EQ(rows.size(), 6u);  // gear_ratio, inertia, k_t, sigma, viscous, coulomb
  const nlohmann::json truth =
      axo::test::read_json(axo::test::source_dir() / "datasets/synthetic/truth.pack.json");
  auto load_with = [&](const std::string& name, double v) {
    nlohmann::json p = truth;
    p.erase("checksum");
    p["parameters"]["joints"]["shoulder"][name] = v;
    return axo::runtime::load_arm_pack(axo::models::seal_pack(p), "test");
  };
  for (const auto& r : rows) {
    EXPECT_NO_THROW(load_with(r.name, r.lo)) << r.name << " at " << r.lo;
    EXPECT_NO_THROW(load_with(r.name, r.hi)) << r.name << " at " << r.hi;
    const double below = r.lo == 0 ? -1e-9 : r.lo * 0.99;
    for (const double v : {below, r.hi * 1.01}) {
      try {
        load_with(r.name, v);
        ADD_FAILURE() << r.name << " = " << v << " loaded";
      } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("shoulder." + r.name), std::string::npos) << e.what();
      }
    }
  }
}
