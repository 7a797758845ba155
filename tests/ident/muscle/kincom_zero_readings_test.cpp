// Where the Kin-Com reads zero (muscle/kincom_zero_readings.hpp), against independent paths: the
// zero readings counted in the Kin-Com exports themselves (the reader, not the objective); the
// split's parts summing to the objective's own MSE; and, at the truth of a simulated session, the
// samples read above zero erring by the force noise alone, (sigma_F l)^2, at two noise levels.
#include "axo/ident/muscle/kincom_zero_readings.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "axo/ident/io/kincom_export.hpp"
#include "axo/ident/synth/synthetic_session.hpp"
#include "support/process.hpp"

using namespace axo;
using namespace axo::ident;

namespace {

struct Measured {
  ZeroReadingSplit split;
  double objective_mse{};
  std::size_t export_samples{}, export_zeros{};  ///< the fit exercises' Kin-Com rows, read back
};

Measured measure(double force_noise_N) {
  const runtime::MuscleRuntimeConfig truth = two_muscle_truth(bundled_wearer_truth());
  const std::vector<SessionExerciseSpec> exercises = bundled_wearer_exercises();
  const SyntheticSession s = simulate_session(truth, exercises, 7, "S-ZERO", true, std::nullopt,
                                              SessionNoise{0.03, force_noise_N});
  const axo::test::TempDir dir("zero-readings");
  for (const auto& [name, text] : s.files) dir.write(name, text);
  Measured m;
  for (const auto& e : exercises) {
    if (e.role != "fit") continue;
    const KinComExport k = read_kincom_export(dir / (e.name + "_kincom.txt"));
    for (double f : k.force_N) m.export_zeros += f == 0.0;
    m.export_samples += k.force_N.size();
  }
  const MuscleModelSetup setup = thesis_muscle_model("2-muscle");
  const CalibrationData data = load_calibration_data(dir / "session.json", setup);
  const FastMuscleObjective objective(data);
  const std::vector<double> x = encode(truth, setup);
  m.split = split_at_zero_readings(objective, x);
  m.objective_mse = objective(x).objective;
  return m;
}

}  // namespace

TEST(KinComZeroReadings, TheTruthErrsByTheForceNoiseWhereTheKinComReads) {
  for (const double sigma_N : {0.5, 1.0}) {
    const Measured m = measure(sigma_N);
    const ZeroReadingSplit& s = m.split;
    // The zeros counted in the exports, not by the objective.
    ASSERT_EQ(s.samples, m.export_samples);
    EXPECT_EQ(s.zero_samples, m.export_zeros);
    EXPECT_GT(s.zero_samples, 0u) << "the session should hold zero readings";
    EXPECT_DOUBLE_EQ(s.zero_fraction(),
                     static_cast<double>(m.export_zeros) / static_cast<double>(m.export_samples));
    // The parts sum to the objective's MSE (the whole-point kernel, another sink).
    EXPECT_NEAR(s.mse_Nm2, m.objective_mse, 1e-9 * m.objective_mse);
    const double read = static_cast<double>(s.samples - s.zero_samples);
    EXPECT_NEAR(s.zero_part_Nm2 + s.read_mse_Nm2 * read / static_cast<double>(s.samples), s.mse_Nm2,
                1e-12 * s.mse_Nm2);
    // Where the Kin-Com reads, the truth errs by the force noise: (sigma_F l)^2, to 10 % (some
    // thousands of samples: a few % of sampling spread, the export's 0.1 N rounding and the
    // noise cut off at zero next to the zeros).
    const double noise_Nm2 = sigma_N * kSimulatedLeverArm_m * sigma_N * kSimulatedLeverArm_m;
    EXPECT_NEAR(s.read_mse_Nm2, noise_Nm2, 0.10 * noise_Nm2) << "sigma_F " << sigma_N << " N";
  }
}

TEST(KinComZeroReadings, RefusesAPointOfTheWrongSize) {
  const runtime::MuscleRuntimeConfig truth = two_muscle_truth(bundled_wearer_truth());
  const SyntheticSession s = simulate_session(truth, bundled_wearer_exercises(), 7, "S-ZERO", true);
  const axo::test::TempDir dir("zero-readings");
  for (const auto& [name, text] : s.files) dir.write(name, text);
  const CalibrationData data =
      load_calibration_data(dir / "session.json", thesis_muscle_model("2-muscle"));
  const FastMuscleObjective objective(data);
  try {
    split_at_zero_readings(objective, std::vector<double>(5, 0.5));
    ADD_FAILURE() << "a point of 5 values was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "split_at_zero_readings: x has 5 values, the objective 26");
  }
}
