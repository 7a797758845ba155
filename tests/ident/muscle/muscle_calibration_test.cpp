// The muscle calibration problem on the bundled wearer: the truth sits at the noise floor and is
// feasible, the constraints of docs/reference/model.md#calibration-bounds-and-constraints are
// measured right, and the PSO improves on a random swarm deterministically.
#include "axo/ident/muscle/muscle_calibration.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/models/hill_parameter_table.hpp"
#include "axo/models/nmse.hpp"
#include "support/golden.hpp"
#include "support/process.hpp"

using namespace axo;
using namespace axo::ident;

namespace {
const std::string kWearer = (test::source_dir() / "datasets/synthetic/wearer").string();
}

TEST(MuscleCalibration, TheTruthIsFeasibleAndExplainsTheFitExercises) {
  const MuscleModelSetup setup = thesis_muscle_model("4-muscle");
  const CalibrationData data = load_calibration_data(kWearer + "/session.json", setup);
  const auto truth =
      runtime::load_muscle_pack(read_pack_file(kWearer + "/truth.pack.json"), "truth");
  // The same pooled definition; the files round arrival times to 1 us, which moves a rate over
  // ~87 s of pooled span by at most 80 Hz x 1e-6 s / 87 s = 1e-6 Hz.
  EXPECT_NEAR(data.emg_rate_Hz, truth->emg_rate_Hz, 1e-6);
  const ReferenceMuscleObjective problem(data);
  ASSERT_EQ(problem.dimension(), 52u);
  const std::vector<double> x = encode(*truth, setup);
  const Evaluation e = problem(x);
  EXPECT_EQ(e.violation, 0.0);
  for (const auto& ex : data.exercises) {
    const double nmse = models::nmse_fitness(ex.torque_Nm, problem.torque(x, ex));
    std::printf("%s (%s): NMSE of the truth %.4f\n", ex.name.c_str(), ex.fit ? "fit" : "validate",
                nmse);
    EXPECT_GT(nmse, 0.97);  // the alignment found is within a sample of the truth
  }
  // Mean squared error of the fit exercises: at most a few times the 0.11 N m force noise squared
  // plus what the 9 ms alignment error leaves.
  EXPECT_LT(e.objective, 1.0);
}

TEST(MuscleCalibration, ConstraintViolationsFollowModelSectionSix) {
  EXPECT_EQ(muscle_constraint_violation(-0.62, -0.55, 581, 191, 323), 0.0);
  EXPECT_EQ(muscle_constraint_violation(-0.87, 0.24, 630, 220, 226), 0.0);  // opposite, |C1| > |C2|
  EXPECT_GT(muscle_constraint_violation(0.42, -0.87, 812, 199, 156), 0.0);  // the thesis's biceps
  EXPECT_GT(muscle_constraint_violation(0.3, 0.2, 812, 199, 156), 0.0);     // both positive
  EXPECT_GT(muscle_constraint_violation(-0.5, -0.5, 400, 199, 256), 0.0);   // L_max <= L_CE0 + L_ts
}

TEST(MuscleCalibration, PsoImprovesOnItsFirstSwarmTheSameWayForAnyThreadCount) {
  const MuscleModelSetup setup = thesis_muscle_model("2-muscle");
  const CalibrationData data = load_calibration_data(kWearer + "/session.json", setup);
  const ReferenceMuscleObjective problem(data);
  PsoSettings s;
  s.particles = 8;
  s.neighbours = 2;
  s.generations = 4;
  s.seed = 7;
  s.threads = 1;
  const BlackBox f = [&](const std::vector<double>& x) { return problem(x); };
  const PsoResult a = ParticleSwarm(s).minimize(f, problem.lower(), problem.upper());
  s.threads = 2;
  const PsoResult b = ParticleSwarm(s).minimize(f, problem.lower(), problem.upper());
  EXPECT_EQ(a.x, b.x);
  ASSERT_EQ(a.best_per_generation.size(), 4u);
  EXPECT_LE(a.best_per_generation.back(), a.best_per_generation.front());
  EXPECT_TRUE(std::isfinite(a.best.objective));
}

TEST(MuscleCalibration, ThesisModeResamplesOntoTheKinComGrid) {
  MuscleModelSetup setup = thesis_muscle_model("2-muscle");
  setup.thesis_emg_mode = true;
  const CalibrationData data = load_calibration_data(kWearer + "/session.json", setup);
  for (const auto& e : data.exercises) {
    EXPECT_EQ(e.window_start, 0u);  // no lead-in: the record is cut to the Kin-Com window
    EXPECT_EQ(e.psi.size(), e.torque_Nm.size());
  }
  // The truth, evaluated through the thesis chain, explains less than through the causal one it
  // was generated with: the modes differ.
  const auto truth =
      runtime::load_muscle_pack(read_pack_file(kWearer + "/truth.pack.json"), "truth");
  MuscleModelSetup four = thesis_muscle_model("4-muscle");
  const CalibrationData causal = load_calibration_data(kWearer + "/session.json", four);
  four.thesis_emg_mode = true;
  const CalibrationData thesis = load_calibration_data(kWearer + "/session.json", four);
  const auto x = encode(*truth, four);
  EXPECT_GT(ReferenceMuscleObjective(thesis)(x).objective,
            ReferenceMuscleObjective(causal)(x).objective);
}

TEST(MuscleFitConfig, BoundsDefaultToTheTableAndAreOverriddenByNameOnly) {
  using axo::models::HillParameter;
  const auto k = static_cast<std::size_t>(HillParameter::F_CEmax);
  const MuscleFitConfig built_in = load_muscle_fit_config("2-muscle");
  EXPECT_EQ(built_in.setup.upper[k], axo::models::hill_info(HillParameter::F_CEmax).upper);
  axo::test::TempDir d;
  const MuscleFitConfig c =
      load_muscle_fit_config("2-muscle", d.write("c.json", R"({"upper": {"F_CEmax": 8000}})"));
  EXPECT_EQ(c.setup.upper[k], 8000);
  EXPECT_EQ(c.setup.lower[k], built_in.setup.lower[k]);
  // A misspelt parameter or key is refused, naming the file and what it did not know.
  for (const char* text : {R"({"upper": {"F_CEmaks": 8000}})", R"({"lowr": {}})"}) {
    const std::string path = d.write("bad.json", text);
    try {
      load_muscle_fit_config("2-muscle", path);
      ADD_FAILURE() << text << " was accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(
          what.find(std::string(text).find("F_CEmaks") != std::string::npos ? "F_CEmaks" : "lowr"),
          std::string::npos)
          << what;
    }
  }
  const std::string inverted = d.write("inv.json", R"({"lower": {"xi": 1}})");
  EXPECT_THROW(load_muscle_fit_config("2-muscle", inverted), InputError);  // lower = upper
}

TEST(MuscleCalibration, TheEarlyObjectiveKeepsTheFirstPartOfEveryFitExercise) {
  const MuscleModelSetup setup = thesis_muscle_model("2-muscle");
  const CalibrationData data = load_calibration_data(kWearer + "/session.json", setup);
  std::size_t total = 0, fit = 0;
  for (const auto& e : data.exercises)
    if (e.fit) {
      total += e.torque_Nm.size();
      ++fit;
    }
  // No more than the data hold: the same data.
  const CalibrationData same = early_calibration_data(data, total);
  ASSERT_EQ(same.exercises.size(), data.exercises.size());
  // A third: each fit exercise cut to the same fraction of its window, its lead-in kept, the
  // first samples unchanged; no validation exercise.
  const CalibrationData early = early_calibration_data(data, total / 3);
  ASSERT_EQ(early.exercises.size(), fit);
  std::size_t kept = 0, k = 0;
  for (const auto& e : data.exercises) {
    if (!e.fit) continue;
    const CalibrationExercise& c = early.exercises[k++];
    EXPECT_EQ(c.name, e.name);
    EXPECT_NEAR(static_cast<double>(c.torque_Nm.size()),
                static_cast<double>(e.torque_Nm.size()) / 3.0, 1.0);
    EXPECT_EQ(c.window_start, e.window_start);
    EXPECT_EQ(c.psi.size(), c.window_start + c.torque_Nm.size());
    EXPECT_EQ(c.elbow_deg.size(), c.psi.size());
    EXPECT_TRUE(std::equal(c.torque_Nm.begin(), c.torque_Nm.end(), e.torque_Nm.begin()));
    kept += c.torque_Nm.size();
  }
  EXPECT_LE(kept, total / 3);
  EXPECT_GE(kept, total / 3 - fit);
}

TEST(MuscleCalibration, AnEarlyObjectiveWithAMinimumPerExerciseKeepsTheFirstExercisesOnly) {
  const MuscleModelSetup setup = thesis_muscle_model("2-muscle");
  const CalibrationData data = load_calibration_data(kWearer + "/session.json", setup);
  std::vector<const CalibrationExercise*> fit;
  std::size_t total = 0;
  for (const auto& e : data.exercises)
    if (e.fit) {
      fit.push_back(&e);
      total += e.torque_Nm.size();
    }
  ASSERT_GE(fit.size(), 2u);
  const std::size_t budget = total / 3;
  // Room for two exercises of budget / 2: the first two fit exercises, budget / 2 samples each.
  const CalibrationData two = early_calibration_data(data, budget, budget / 2);
  ASSERT_EQ(two.exercises.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(two.exercises[k].name, fit[k]->name);
    EXPECT_EQ(two.exercises[k].torque_Nm.size(), budget / 2);
    EXPECT_EQ(two.exercises[k].window_start, fit[k]->window_start);
    EXPECT_EQ(two.exercises[k].psi.size(), fit[k]->window_start + budget / 2);
    EXPECT_TRUE(std::equal(two.exercises[k].torque_Nm.begin(), two.exercises[k].torque_Nm.end(),
                           fit[k]->torque_Nm.begin()));
  }
  // A minimum above the budget: one exercise, the first, with the whole budget.
  const CalibrationData one = early_calibration_data(data, budget, budget + 1);
  ASSERT_EQ(one.exercises.size(), 1u);
  EXPECT_EQ(one.exercises[0].name, fit[0]->name);
  EXPECT_EQ(one.exercises[0].torque_Nm.size(), std::min(budget, fit[0]->torque_Nm.size()));
  // Room for more exercises than there are: all of them, none longer than it was.
  const CalibrationData all = early_calibration_data(data, budget, 1);
  ASSERT_EQ(all.exercises.size(), fit.size());
  for (std::size_t k = 0; k < fit.size(); ++k)
    EXPECT_LE(all.exercises[k].torque_Nm.size(), fit[k]->torque_Nm.size());
}
