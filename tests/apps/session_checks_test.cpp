// The session checked before work, through axo-fit-muscle: each thing a lab can get wrong in a
// manifest that the formats cannot show is refused (exit 1) naming the manifest's line, before the
// calibration, with nothing written: an offset_s past the EMG recording (1e308, 10000), bands
// declared the other way round, a file named by two exercises, the IMU files of the two armbands
// swapped (the forearm's gravity turns with the elbow), and a lever arm that differs from the
// Kin-Com's; a lever_arm_note turns the last into a warning.
#include "axo/ident/muscle/session_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "axo/ident/io/json_field_line.hpp"
#include "support/golden.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// A copy of the bundled wearer whose manifest `edit` changed; returns the manifest's path.
std::string edited_session(const axo::test::TempDir& t, const std::string& name,
                           const std::function<void(json&)>& edit) {
  const fs::path dir = t.path() / name;
  fs::copy(axo::test::source_dir() / "datasets/synthetic/wearer", dir, fs::copy_options::recursive);
  json m = json::parse(axo::test::slurp(dir / "session.json"));
  edit(m);
  std::ofstream(dir / "session.json") << m.dump(2) << "\n";
  return (dir / "session.json").string();
}

struct Outcome {
  int code;
  std::string out;
};

Outcome calibrate(const axo::test::TempDir& t, const std::string& session) {
  const auto r = axo::test::run_command(axo::test::app("axo-fit-muscle") + " --session " + session +
                                        " --evaluations 24 --polish-iterations 1 --accept-poor "
                                        "--quiet --out " +
                                        (t / "out.pack.json"));
  return {r.exit_code(), r.output};
}

}  // namespace

TEST(SessionChecks, EachMistakeIsRefusedNamingTheManifestsLine) {
  axo::test::TempDir t("session-checks");
  struct Case {
    std::string name;
    std::function<void(json&)> edit;
    std::string line_holds, says;
  };
  const std::vector<Case> cases = {
      {"offset-huge", [](json& m) { m["exercises"][1]["offset_s"] = 1e308; },
       "\"offset_s\": 1e+308", "past the end of its EMG recording"},
      {"offset-10000", [](json& m) { m["exercises"][1]["offset_s"] = 10000; },
       "\"offset_s\": 10000", "past the end of its EMG recording"},
      {"bands",
       [](json& m) {
         m["bands"] = {{"0", "forearm"}, {"1", "upper-arm"}};
       },
       "\"0\": \"forearm\"", "band 0 is the upper-arm band"},
      {"same-file", [](json& m) { m["exercises"][2]["kincom"] = m["exercises"][0]["kincom"]; },
       "\"kincom\": \"flexion-1_kincom.txt\"", "is already named by 'exercises[0].kincom'"},
      {"swapped-imu",
       [](json& m) {
         for (auto& e : m["exercises"]) e["imu"] = {{"0", e["imu"]["1"]}, {"1", e["imu"]["0"]}};
       },
       "\"imu\"", "the armbands look swapped"},
      {"lever-arm", [](json& m) { m["lever_arm_m"] = 0.30; }, "\"lever_arm_m\": 0.3",
       "has a lever arm of 0.22 m, the session's lever_arm_m is 0.3 m"},
  };
  for (const Case& c : cases) {
    const std::string session = edited_session(t, c.name, c.edit);
    const Outcome o = calibrate(t, session);
    EXPECT_EQ(o.code, 1) << c.name << "\n" << o.out;
    // For a duplicate the second naming is the refused one: the last line holding the text.
    const std::string text = axo::test::slurp(session);
    const auto at = c.name == "same-file" ? text.rfind(c.line_holds) : text.find(c.line_holds);
    ASSERT_NE(at, std::string::npos) << c.name;
    const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
    EXPECT_NE(o.out.find(session + ":" + std::to_string(line) + ": "), std::string::npos)
        << c.name << ": line " << line << "\n"
        << o.out;
    EXPECT_NE(o.out.find(c.says), std::string::npos) << c.name << "\n" << o.out;
    EXPECT_EQ(o.out.find("Kin-Com start"), std::string::npos) << c.name << ": aligned first";
    EXPECT_FALSE(fs::exists(t / "out.pack.json")) << c.name;
  }
}

TEST(SessionChecks, ALeverArmNoteMakesTheDifferenceAWarning) {
  axo::test::TempDir t("session-note");
  const std::string session = edited_session(t, "noted", [](json& m) {
    m["lever_arm_m"] = 0.30;
    for (auto& e : m["exercises"]) e["lever_arm_note"] = "pad moved for this wearer's forearm";
  });
  const Outcome o = calibrate(t, session);
  EXPECT_EQ(o.code, 0) << o.out;
  EXPECT_NE(o.out.find("warning: the Kin-Com export flexion-1_kincom.txt"), std::string::npos)
      << o.out;
  EXPECT_NE(o.out.find("(pad moved for this wearer's forearm)"), std::string::npos) << o.out;
}

TEST(SessionChecks, TheGravityTurnOfAStillAndOfATurningBand) {
  // Closed forms: a still accelerometer turns 0 deg; one turning uniformly through 90 deg in a
  // plane has its mean direction at 45 deg, so 95 % of its samples lie within 0.95 * 45 deg.
  axo::ident::MyoImuLog still, turning;
  for (int k = 0; k <= 1000; ++k) {
    const double a = 0.5 * M_PI * k / 1000.0;
    still.accel_m_s2.push_back({0.0, -9.81, 0.0});
    turning.accel_m_s2.push_back({9.81 * std::sin(a), -9.81 * std::cos(a), 0.0});
  }
  EXPECT_NEAR(axo::ident::gravity_turn_deg(still), 0.0, 1e-9);
  EXPECT_NEAR(axo::ident::gravity_turn_deg(turning), 0.95 * 45.0, 0.1);
}

TEST(JsonFieldLine, FindsKeysAndIndicesPastStringsAndNesting) {
  const std::string text =
      "{\n  \"a\": \"x{[,\\\"\",\n  \"b\": [\n    {\"c\": 1},\n    {\"c\": 2,\n     \"d\": "
      "[3]}\n  ]\n}\n";
  using axo::ident::json_field_line;
  EXPECT_EQ(json_field_line(text, {"a"}), 2);
  EXPECT_EQ(json_field_line(text, {"b"}), 3);
  EXPECT_EQ(json_field_line(text, {"b", std::size_t{1}}), 5);
  EXPECT_EQ(json_field_line(text, {"b", std::size_t{1}, "d"}), 6);
  EXPECT_EQ(json_field_line(text, {"b", std::size_t{2}}), 0);
  EXPECT_EQ(json_field_line(text, {"z"}), 0);
}
