// The verdict in words and figures: the digits an NMSE needs, and the causes a failing pack shows.
#include "axo/ident/validate/verdict_explanation.hpp"

#include <gtest/gtest.h>

using axo::ident::explain_verdict;
using axo::ident::fitness_text;
using axo::ident::margin_text;
using axo::ident::PackValidation;

namespace {

PackValidation muscle_pack(double flexion_nmse) {
  PackValidation p;
  p.kind = axo::models::PackKind::muscle;
  p.requirement = 0.75;
  p.pooled_nmse = 0.95;
  p.records.resize(2);
  p.records[0].name = "w/flexion-2";
  p.records[0].nmse = flexion_nmse;
  p.records[1].name = "w/extension-2";
  p.records[1].nmse = 0.97;
  p.pack = {{"parameters", {{"muscles", {{{"name", "biceps"}}, {{"name", "triceps"}}}}}},
            {"fit", {{"records", {{{"name", "flexion-1"}, {"nmse", 0.2689}}}}}},
            {"at_bound", {{{"name", "biceps.A"}}, {{"name", "biceps.xi"}}}},
            {"poorly_identifiable", {"biceps.C2"}}};
  return p;
}

bool has_cause(const axo::ident::VerdictExplanation& e, const std::string& text) {
  for (const auto& c : e.causes)
    if (c.seen.find(text) != std::string::npos && !c.to_try.empty()) return true;
  return false;
}

}  // namespace

TEST(FitnessText, KeepsTwoSignificantDigitsOfTheGapToOne) {
  EXPECT_EQ(fitness_text(0.2322), "0.2322");
  EXPECT_EQ(fitness_text(0.9315), "0.9315");
  EXPECT_EQ(fitness_text(0.9999), "0.99990");           // 1 - E = 1.0e-4
  EXPECT_EQ(fitness_text(0.99995), "0.999950");         // never "1" or "1.0000"
  EXPECT_EQ(fitness_text(0.999999999), "0.999999999");  // at most nine decimals
  EXPECT_EQ(fitness_text(-3.5), "-3.5000");
  EXPECT_EQ(margin_text(0.99995, 0.99995 - 0.8), "+0.199950");
  EXPECT_EQ(margin_text(0.2322, 0.2322 - 0.75), "-0.5178");
}

TEST(VerdictExplanation, APassingPackHasNoCauses) {
  const auto e = explain_verdict(muscle_pack(0.90));
  EXPECT_TRUE(e.passes);
  EXPECT_TRUE(e.failing_records.empty());
  EXPECT_TRUE(e.causes.empty());
  EXPECT_EQ(axo::ident::verdict_words(muscle_pack(0.90)), "PASS");
}

TEST(VerdictExplanation, AFailingMusclePackNamesWhatThePackShows) {
  const PackValidation p = muscle_pack(0.2322);
  EXPECT_EQ(axo::ident::verdict_words(p), "FAIL (pooled passes, 1 of 2 records fail)");
  const auto e = explain_verdict(p);
  EXPECT_FALSE(e.passes);
  ASSERT_EQ(e.failing_records.size(), 1u);
  EXPECT_EQ(e.failing_records[0], "w/flexion-2 (NMSE 0.2322)");
  EXPECT_TRUE(has_cause(e, "the fit record flexion-1 already scores 0.2689"));
  EXPECT_TRUE(has_cause(e, "2 parameter(s) on a bound (biceps.A, biceps.xi)"));
  EXPECT_TRUE(has_cause(e, "1 parameter(s) the data do not place (biceps.C2)"));
  EXPECT_TRUE(has_cause(e, "the model has 2 muscles (biceps, triceps)"));
  EXPECT_FALSE(has_cause(e, "margin"));  // no alignment found by correlation here
}

TEST(VerdictExplanation, AnAmbiguousAlignmentOfAFailingRecordIsACause) {
  PackValidation p = muscle_pack(0.2322);
  p.records[0].alignment = axo::ident::Alignment{};
  p.records[0].alignment->margin = 0.02;
  EXPECT_TRUE(has_cause(explain_verdict(p),
                        "w/flexion-2: the Kin-Com start was found with a "
                        "margin of 0.020"));
  p.records[0].offset_from_manifest = true;  // the manifest gave it: not a cause
  EXPECT_FALSE(has_cause(explain_verdict(p), "margin"));
}

TEST(VerdictExplanation, AFailingPackShowingNothingSaysSo) {
  PackValidation p;
  p.kind = axo::models::PackKind::joint_motor;
  p.requirement = 0.8;
  p.pooled_nmse = 0.5;
  p.records.resize(1);
  p.records[0].name = "motor1_rs_60_0.2.log";
  p.records[0].nmse = 0.5;
  p.pack = {{"fit", {{"records", {{{"name", "a.log"}, {"nmse", 0.99}}}}}}};
  const auto e = explain_verdict(p);
  ASSERT_EQ(e.causes.size(), 1u);
  EXPECT_EQ(e.causes[0].seen, "no cause the pack itself shows");
  EXPECT_EQ(axo::ident::verdict_words(p), "FAIL");
}
