// The LM polish and the identifiability analysis: from the truth perturbed by 3 % of
// every range the polish comes back to the truth's objective on a model-generated session with
// the true offsets; marginal errors are never below conditional ones (a property of any
// covariance); a parameter with no effect on the torque is flagged poorly identifiable.
#include "axo/ident/muscle/muscle_polish.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/synth/synthetic_session.hpp"
#include "support/golden.hpp"

using namespace axo;
using namespace axo::ident;
namespace fs = std::filesystem;

namespace {

struct Session {
  CalibrationData data;
  runtime::MuscleRuntimeConfig truth;
};

const Session& session() {
  static const Session s = [] {
    const fs::path dir = fs::path(AXO_TEST_BINARY_DIR) / "polish-2-muscle";
    fs::create_directories(dir);
    const runtime::MuscleRuntimeConfig truth = two_muscle_truth(second_wearer_truth());
    const SyntheticSession sim =
        simulate_session(truth, bundled_wearer_exercises(), 5, "S-POLISH", true);
    for (const auto& [name, text] : sim.files) write_file_atomically((dir / name).string(), text);
    return Session{
        load_calibration_data((dir / "session.json").string(), thesis_muscle_model("2-muscle")),
        *runtime::load_muscle_pack(sim.truth_pack, "truth")};
  }();
  return s;
}

}  // namespace

TEST(MusclePolish, ComesBackFromAPerturbedTruth) {
  const Session& s = session();
  const FastMuscleObjective obj(s.data);
  const std::vector<double> xt = encode(s.truth, s.data.setup);
  const double at_truth = obj(xt).objective;
  std::vector<double> x = xt;
  for (std::size_t j = 0; j < x.size(); ++j) {
    if (j % 13 == 3) continue;  // the delays are held by the polish
    const double range = s.data.setup.upper[j % 13] - s.data.setup.lower[j % 13];
    x[j] = std::clamp(x[j] + (j % 2 ? 0.03 : -0.03) * range, s.data.setup.lower[j % 13],
                      s.data.setup.upper[j % 13]);
  }
  ASSERT_EQ(obj.violation(x.data()), 0.0);
  const double start = obj(x).objective;
  PolishSettings ps;
  ps.threads = 2;
  ps.max_iterations = 40;
  const PolishResult r = polish_muscle_fit(obj, s.data.setup, x, ps);
  std::printf("objective: truth %.5g, perturbed %.5g, polished %.5g (%d iterations, %ld evals)\n",
              at_truth, start, r.best.objective, r.iterations, r.evaluations);
  EXPECT_GT(start, 1.5 * at_truth);  // the perturbation mattered
  EXPECT_LE(r.best.objective, 1.02 * at_truth);
  EXPECT_EQ(r.best.violation, 0.0);
  for (std::size_t j = 0; j < x.size(); ++j) {
    EXPECT_GE(r.x[j], s.data.setup.lower[j % 13]);
    EXPECT_LE(r.x[j], s.data.setup.upper[j % 13]);
  }
  EXPECT_THROW(polish_muscle_fit(obj, s.data.setup, std::vector<double>(25, 0.5), ps),
               std::invalid_argument);
}

TEST(MusclePolish, MarginalErrorsBoundConditionalOnesAndAFlatParameterIsFlagged) {
  const Session& s = session();
  const FastMuscleObjective obj(s.data);
  std::vector<double> x = encode(s.truth, s.data.setup);
  // With S_PE at 20 the passive force is F_PEmax / (e^20 - 1) (e^(20 dl / dL) - 1): negligible
  // unless dl nears dL, so L_max (which sets only dL) has no visible effect.
  x[9] = 19.99;
  x[4] = 899.0;
  const MuscleUncertainty u = muscle_uncertainty(obj, s.data.setup, x, 2);
  ASSERT_EQ(u.names.size(), 26u);
  EXPECT_EQ(u.names[4], "biceps.L_max_mm");
  EXPECT_FALSE(u.identifiable[4]);
  EXPECT_FALSE(u.identifiable[3]);  // the delay is held
  int identified = 0;
  for (std::size_t j = 0; j < u.names.size(); ++j) {
    if (u.marginal_se[j] && u.conditional_se[j]) {
      EXPECT_GE(*u.marginal_se[j], *u.conditional_se[j] * (1 - 1e-9)) << u.names[j];
    }
    if (u.identifiable[j]) {
      ++identified;
      ASSERT_TRUE(u.marginal_se[j].has_value());
      EXPECT_LE(*u.marginal_se[j], 0.5 * (s.data.setup.upper[j % 13] - s.data.setup.lower[j % 13]));
    }
  }
  EXPECT_GE(identified, 8);  // the activation and force-length shape are well determined
  EXPECT_GE(u.variance_inflation, 1.0);
}
