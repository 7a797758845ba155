// The pack-quality rule (pack_quality.hpp) on pack bodies written by hand, one clause at a time:
// each body differs from a good one by exactly the clause under test.
#include "axo/ident/base/pack_quality.hpp"

#include <gtest/gtest.h>

using namespace axo;
using namespace axo::ident;
using nlohmann::json;

namespace {

json good_joint() {
  return {{"fit", {{"nmse", 0.99}, {"records", {{{"name", "a"}, {"nmse", 0.99}}}}}},
          {"validation", {{"nmse", 0.95}, {"records", {{{"name", "v"}, {"nmse", 0.95}}}}}},
          {"at_bound", json::array()},
          {"identifiable",
           {{"k_t_over_J", {{"value", 1650.0}, {"std_error", 1.0}}},
            {"sigma", {{"value", 0.09}, {"std_error", 1e-4}}}}}};
}

}  // namespace

TEST(PackQuality, AGoodPackIsNotPoorAndIsJudgedOnItsValidation) {
  const PackQuality q = assess_pack_quality(good_joint(), models::PackKind::joint_motor);
  EXPECT_FALSE(q.poor);
  EXPECT_EQ(q.judged_on, "validation");
  EXPECT_DOUBLE_EQ(q.pooled_nmse, 0.95);
  EXPECT_DOUBLE_EQ(q.requirement, 0.8);
  EXPECT_EQ(quality_verdict_line(q, true).rfind("verdict: GOOD pack", 0), 0u);
}

TEST(PackQuality, EachClauseMakesAPackPoor) {
  const auto poor = [](const json& body, models::PackKind k = models::PackKind::joint_motor) {
    return assess_pack_quality(body, k);
  };
  json low_pooled = good_joint();
  low_pooled["validation"]["nmse"] = 0.79;
  EXPECT_TRUE(poor(low_pooled).poor);
  json one_record = good_joint();  // pooled passes, one record does not
  one_record["validation"]["records"].push_back({{"name", "w"}, {"nmse", 0.5}});
  const PackQuality r = poor(one_record);
  ASSERT_TRUE(r.poor);
  EXPECT_NE(r.reasons[0].find("w (0.500 < 0.80)"), std::string::npos) << r.reasons[0];
  json bound = good_joint();
  bound["at_bound"].push_back({{"name", "sigma"}, {"bound", "upper"}, {"value", 10.0}});
  EXPECT_TRUE(poor(bound).poor);
  json no_se = good_joint();
  no_se["identifiable"]["sigma"]["std_error"] = nullptr;
  EXPECT_TRUE(poor(no_se).poor);
  json arm = good_joint();
  arm.erase("identifiable");
  arm["joint_packs"] = {{{"joint", "elbow"}, {"path", "e.json"}, {"poor", true}}};
  EXPECT_TRUE(poor(arm, models::PackKind::arm).poor);
  json muscle = good_joint();
  muscle["poorly_identifiable"] = {"biceps.C2"};
  const PackQuality m = poor(muscle, models::PackKind::muscle);
  EXPECT_TRUE(m.poor);
  EXPECT_DOUBLE_EQ(m.requirement, 0.75);
}

TEST(PackQuality, WithoutValidationTheFitIsJudgedPooledAndNoLagIsNotABound) {
  json body = good_joint();
  body["validation"] = {{"nmse", nullptr}, {"records", json::array()}};
  // A short fit fragment below the requirement does not make the pack poor: the pooled fit does.
  body["fit"]["records"].push_back({{"name", "fragment"}, {"nmse", -0.7}});
  body["at_bound"].push_back(
      {{"name", "current_monitor_time_constant"}, {"bound", "lower"}, {"value", 0.0}});
  const PackQuality q = assess_pack_quality(body, models::PackKind::joint_motor);
  EXPECT_FALSE(q.poor) << (q.reasons.empty() ? "" : q.reasons[0]);
  EXPECT_EQ(q.judged_on, "fit");
  body["fit"]["nmse"] = 0.7;
  EXPECT_TRUE(assess_pack_quality(body, models::PackKind::joint_motor).poor);
  // The arm's records are judged by their worse joint.
  json arm = {{"validation",
               {{"nmse", 0.9},
                {"records", {{{"name", "p"}, {"nmse_shoulder", 0.95}, {"nmse_elbow", 0.6}}}}}}};
  EXPECT_TRUE(assess_pack_quality(arm, models::PackKind::arm).poor);
}
