// What the commands used to do themselves and now ask the library for: each
// entry point on its own, against the bundled dataset or a closed form.
#include <gtest/gtest.h>

#include "axo/ident/io/file_summary.hpp"
#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/muscle/muscle_calibration_run.hpp"
#include "axo/ident/synth/bundled_dataset.hpp"
#include "axo/ident/synth/synthetic_lab.hpp"
#include "axo/ident/validate/pack_validation.hpp"
#include "support/golden.hpp"

using namespace axo::ident;

namespace {
const std::string kData = (axo::test::source_dir() / "datasets/synthetic").string();

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(accepted)";
}
}  // namespace

TEST(LibraryEntryPoints, TheRecordedCommandLeavesOutOneOptionAndItsValue) {
  const char* argv[] = {"axo-fit-muscle", "--threads", "4",       "--seed=1",
                        "--threads=2",    "--out",     "a b.json"};
  EXPECT_EQ(command_line_without(7, argv, "--threads"), "axo-fit-muscle --seed=1 --out 'a b.json'");
  EXPECT_EQ(command_line_without(7, argv, "--nothing"), command_line(7, argv));
}

TEST(LibraryEntryPoints, CalibrationSettingsAreTheMethodsDefaultsWithTheUsersOverrides) {
  const CalibrationRunSettings d = calibration_settings("cmaes-lm", "2-muscle", {});
  EXPECT_EQ(d.method, "cmaes-lm");
  EXPECT_EQ(d.starts, 1);
  EXPECT_EQ(d.cmaes.max_evaluations, 10000);
  EXPECT_EQ(d.cmaes.run_evaluations, 5000);
  EXPECT_EQ(d.cmaes.early_fit_samples, 4000u);
  EXPECT_EQ(d.cmaes.early_min_record_samples, 2000u);
  const CalibrationRunSettings four = calibration_settings("cmaes-lm", "4-muscle", {});
  EXPECT_EQ(four.cmaes.max_evaluations, 120000);
  EXPECT_EQ(four.cmaes.run_evaluations, 20000);
  EXPECT_TRUE(four.cmaes.diagonal);
  EXPECT_TRUE(d.cmaes.diagonal);
  EXPECT_EQ(four.cmaes.early_fit_samples, 2000u);
  EXPECT_EQ(four.cmaes.early_min_record_samples, 1000u);
  EXPECT_TRUE(four.cmaes.early_projection);
  EXPECT_TRUE(d.cmaes.early_projection);
  EXPECT_EQ(four.polish_screen_iterations, 10);
  EXPECT_TRUE(four.polish_recombination);
  EXPECT_EQ(calibration_settings("pso", "2-muscle", {}).starts, 200);
  CalibrationOverrides o;
  o.starts = 3;
  o.evaluations = 700;
  o.particles = 3;  // narrower than PaGMO's ring of 4: the ring shrinks to fit
  o.seed = 9;
  const CalibrationRunSettings s = calibration_settings("pso-lm", "2-muscle", o);
  EXPECT_EQ(s.starts, 3);
  EXPECT_EQ(s.cmaes.max_evaluations, 700);
  EXPECT_EQ(s.evaluations, 700);
  EXPECT_EQ(s.pso.particles, 3);
  EXPECT_EQ(s.pso.neighbours, 2);
  EXPECT_EQ(s.seed, 9u);
  EXPECT_EQ(refusal([] { calibration_settings("bfgs", "2-muscle", {}); }),
            "optimizer 'bfgs': expected cmaes-lm, pso-lm, pso or nlopt");
  EXPECT_EQ(refusal([] { calibration_settings("pso", "3-muscle", {}); }),
            "model '3-muscle': expected 2-muscle or 4-muscle");
}

TEST(LibraryEntryPoints, EveryKindOfFileIsToldFromItsFirstLine) {
  const std::pair<std::string, std::string> cases[] = {
      {"/elbow/motor1_rs_60_0.1.log", "rad/s, current"},
      {"/elbow/input_rs_60_0.1.log", "channel 1 enabled in"},
      {"/wearer/flexion-1_kincom.txt", "Kin-Com flexion"},
      {"/wearer/flexion-1_emg0.csv", "Myo EMG"},
      {"/wearer/flexion-1_imu1.csv", "Myo IMU"},
      {"/wearer/session.json", "session of subject S-SYN, 4 exercises, 2 band(s)"},
      {"/wearer/truth.pack.json", "muscle pack from axo-simulate"},
      {"/truth.pack.json", "arm pack from axo-simulate"}};
  for (const auto& [file, says] : cases)
    EXPECT_NE(summarize_file(kData + file).find(says), std::string::npos)
        << file << ": " << summarize_file(kData + file);
}

TEST(LibraryEntryPoints, APackIsScoredOnTheDataOfItsKindOrRefusedNamingBoth) {
  ValidationData motor_only;
  motor_only.motor_logs = {kData + "/elbow/motor1_rs_60_0.15.log"};
  const std::string muscle = kData + "/wearer/truth.pack.json";
  EXPECT_NE(refusal([&] { validate_pack(muscle, read_pack_file(muscle), motor_only); })
                .find("field 'kind': a 'muscle' pack does not fit motor logs (expected "
                      "'joint-motor')"),
            std::string::npos);
  ValidationData sessions;
  sessions.sessions = {kData + "/wearer/session.json"};
  const PackValidation v = validate_pack(muscle, read_pack_file(muscle), sessions);
  EXPECT_EQ(v.kind, axo::models::PackKind::muscle);
  EXPECT_EQ(v.records.size(), 2u);  // the two validation exercises
}

TEST(LibraryEntryPoints, ASimulationRunsOnTheReferenceValuesOrAPacksJoints) {
  const SimulationTruth r = simulation_truth("");
  EXPECT_EQ(r.source, kReferenceValuesSource);
  EXPECT_EQ(r.params.joint[1].motor.torque_constant_Nm_per_A,
            reference_truth().joint[1].motor.torque_constant_Nm_per_A);
  const SimulationTruth a = simulation_truth(kData + "/truth.pack.json");
  EXPECT_EQ(a.sha256, file_sha256(kData + "/truth.pack.json"));
  EXPECT_NE(refusal([&] {
              simulation_truth(kData + "/wearer/truth.pack.json");
            }).find("axo-simulate needs an arm or joint-motor pack, not 'muscle'"),
            std::string::npos);
  EXPECT_EQ(default_bench_offset_A(axo::models::JointId::elbow), 0.4);
  EXPECT_EQ(default_bench_offset_A(axo::models::JointId::shoulder), 1.0);
}
