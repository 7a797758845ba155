// Recovery: on wearers whose torque the model itself generated, the default calibration
// (cmaes-lm, through alignment by cross-correlation as the tool runs it) reaches the validation
// NMSE the issue asks for: >= 0.95 with the 2-muscle model, >= 0.93 with the 4-muscle model. The
// test prints, per parameter, the truth, the estimate, its marginal standard error and whether the
// data identify it (the README's table comes from this output).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <thread>

#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/muscle/muscle_calibration_run.hpp"
#include "axo/ident/muscle/muscle_objective.hpp"
#include "axo/ident/muscle/muscle_polish.hpp"
#include "axo/ident/synth/synthetic_session.hpp"
#include "axo/models/nmse.hpp"
#include "support/golden.hpp"

using namespace axo;
using namespace axo::ident;
namespace fs = std::filesystem;

namespace {

double recover(const std::string& manifest, const runtime::MuscleRuntimeConfig& truth,
               const std::string& model) {
  const MuscleModelSetup setup = thesis_muscle_model(model);
  const CalibrationData data = load_calibration_data(manifest, setup);
  const ReferenceMuscleObjective problem(data);
  const FastMuscleObjective obj(data);
  CalibrationRunSettings s = default_calibration_settings("cmaes-lm", model);
  s.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::atomic<bool> stop{false};
  const CalibrationRun run = run_calibration(problem, s, {}, stop);
  const StartResult& best = run.starts[run.best];
  EXPECT_EQ(best.best.violation, 0.0);
  std::vector<std::vector<double>> model_tau;
  std::vector<std::span<const double>> ms, hs;
  for (std::size_t e = 0; e < data.exercises.size(); ++e)
    if (!data.exercises[e].fit) model_tau.push_back(obj.torque(best.x, e));
  std::size_t k = 0;
  for (const auto& e : data.exercises)
    if (!e.fit) {
      ms.emplace_back(e.torque_Nm);
      hs.emplace_back(model_tau[k]);
      std::printf("  %s: validation NMSE %.4f\n", e.name.c_str(),
                  models::nmse_fitness(e.torque_Nm, model_tau[k]));
      ++k;
    }
  const double pooled = models::nmse_fitness_pooled(ms, hs);
  const std::vector<double> xt = encode(truth, setup);
  const double floor = obj(xt).objective;
  std::printf("%s: fit MSE %.4g (truth %.4g), pooled validation NMSE %.4f\n", model.c_str(),
              best.best.objective, floor, pooled);
  const MuscleUncertainty u = muscle_uncertainty(obj, setup, best.x, s.threads);
  std::printf("| parameter | truth | estimate | error / range | marginal SE | identified |\n");
  for (std::size_t j = 0; j < xt.size(); ++j) {
    const double range = setup.upper[j % 13] - setup.lower[j % 13];
    std::printf("| %s | %.4g | %.4g | %+.2f | %s | %s |\n", u.names[j].c_str(), xt[j], best.x[j],
                (best.x[j] - xt[j]) / range,
                u.marginal_se[j] ? std::to_string(*u.marginal_se[j]).c_str() : "-",
                !u.at_bound[j].empty() ? ("at " + u.at_bound[j] + " bound").c_str()
                : j % 13 == 3          ? "held (grid samples)"
                : u.identifiable[j]    ? "yes"
                                       : "poorly");
  }
  return pooled;
}

}  // namespace

TEST(MuscleRecovery, TwoMuscleWearerGeneratedByTheTwoMuscleModel) {
  const fs::path dir = fs::path(AXO_TEST_BINARY_DIR) / "recovery-2-muscle";
  fs::create_directories(dir);
  const runtime::MuscleRuntimeConfig truth = two_muscle_truth(bundled_wearer_truth());
  const SyntheticSession s = simulate_session(truth, bundled_wearer_exercises(), 21);
  for (const auto& [name, text] : s.files) write_file_atomically((dir / name).string(), text);
  EXPECT_GE(recover((dir / "session.json").string(),
                    *runtime::load_muscle_pack(s.truth_pack, "truth"), "2-muscle"),
            0.95);
}

TEST(MuscleRecovery, FourMuscleBundledWearer) {
  const std::string w = (test::source_dir() / "datasets/synthetic/wearer").string();
  const auto truth = runtime::load_muscle_pack(read_pack_file(w + "/truth.pack.json"), "truth");
  EXPECT_GE(recover(w + "/session.json", *truth, "4-muscle"), 0.93);
}
