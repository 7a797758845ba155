// The bundled wearer session (datasets/synthetic/wearer): it loads through the strict readers;
// the on-arm streaming estimator equals the offline muscle model on its validation exercises to
// 1e-12; and the Kin-Com torque is explained by the true muscle pack.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "axo/ident/io/kincom_export.hpp"
#include "axo/ident/io/myo_log.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/io/session_manifest.hpp"
#include "axo/ident/muscle/muscle_exercise_model.hpp"
#include "axo/models/nmse.hpp"
#include "axo/runtime/torque_estimator.hpp"
#include "support/golden.hpp"

using namespace axo;
using namespace axo::ident;

namespace {

const std::string kWearer = (test::source_dir() / "datasets/synthetic/wearer").string();

struct Loaded {
  SessionExercise ex;
  KinComExport kincom;
  std::array<EmgStream, 2> emg;
  double kincom_start_s;
  std::vector<double> elbow_deg;
};

std::vector<Loaded> load_all() {
  const SessionManifest m = read_session_manifest(kWearer + "/session.json");
  const auto truth = read_pack_file(kWearer + "/truth.pack.json");
  std::vector<Loaded> out;
  for (const auto& ex : m.exercises) {
    Loaded l;
    l.ex = ex;
    l.kincom = read_kincom_export(ex.kincom_path);
    for (const auto& [band, path] : ex.emg_path) {
      const MyoEmgLog e = read_myo_emg(path);
      l.emg[band].time_s = e.time_s;
      l.emg[band].pod = e.pod;
    }
    // The true alignment (finding it is the alignment's job).
    l.kincom_start_s = l.emg[0].time_s.front() + truth["alignment_truth"][ex.name].get<double>();
    for (double a : l.kincom.angle_rad) l.elbow_deg.push_back(a * 180 / std::numbers::pi);
    out.push_back(std::move(l));
  }
  return out;
}

}  // namespace

TEST(WearerSession, LoadsThroughTheReadersAtTheMyosRate) {
  const auto all = load_all();
  ASSERT_EQ(all.size(), 4u);
  int fit = 0;
  for (const auto& l : all) {
    fit += l.ex.role == ExerciseRole::fit;
    for (int b = 0; b < 2; ++b) {
      const auto& t = l.emg[b].time_s;
      const double rate = static_cast<double>(t.size() - 1) / (t.back() - t.front());
      EXPECT_GT(rate, 75.0);  // docs/reference/formats.md#myo-emg-and-imu-logs: 75-85 Hz effective
      EXPECT_LT(rate, 85.0);
    }
    EXPECT_GT(l.kincom_start_s, l.emg[0].time_s.front());  // the Myo starts first
  }
  EXPECT_EQ(fit, 2);
}

TEST(WearerSession, StreamingEstimatorEqualsTheOfflineModelOnValidationExercises) {
  const auto cfg = runtime::load_muscle_pack(read_pack_file(kWearer + "/truth.pack.json"), "truth");
  int checked = 0;
  for (const auto& l : load_all()) {
    if (l.ex.role != ExerciseRole::validate) continue;
    const ExerciseModelOutput offline =
        simulate_exercise_torque(*cfg, l.emg, l.kincom_start_s, l.elbow_deg);
    runtime::TorqueEstimator est(cfg);
    const double first = std::min(l.emg[0].time_s.front(), l.emg[1].time_s.front());
    const long lead = static_cast<long>(std::floor((l.kincom_start_s - first) / 0.01));
    std::array<std::size_t, 2> next{0, 0};
    for (long j = -lead; j < static_cast<long>(l.elbow_deg.size()); ++j) {
      const double t = l.kincom_start_s + static_cast<double>(j) * 0.01;
      for (int b = 0; b < 2; ++b)  // samples arrive as they were stamped
        while (next[b] < l.emg[b].time_s.size() && l.emg[b].time_s[next[b]] <= t) {
          est.push_emg(b, l.emg[b].time_s[next[b]], l.emg[b].pod[next[b]]);
          ++next[b];
        }
      est.grid_step(t, l.elbow_deg[j < 0 ? 0 : j], 0.0);
      if (j >= 0) {
        ASSERT_NEAR(est.raw_torque_Nm(), offline.torque_Nm[j], 1e-12) << l.ex.name << " " << j;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 3000);
}

TEST(WearerSession, TheTruePackExplainsTheKinComTorque) {
  const auto cfg = runtime::load_muscle_pack(read_pack_file(kWearer + "/truth.pack.json"), "truth");
  for (const auto& l : load_all()) {
    const ExerciseModelOutput m =
        simulate_exercise_torque(*cfg, l.emg, l.kincom_start_s, l.elbow_deg);
    // The pad measures a force magnitude: where the model's torque has the other sign the
    // export clips at zero, so score where it has the exercise's sign.
    const double sign = l.kincom.exercise == Exercise::flexion ? 1.0 : -1.0;
    std::vector<double> meas, model;
    for (std::size_t k = 0; k < m.torque_Nm.size(); ++k)
      if (sign * m.torque_Nm[k] > 0.5) {
        meas.push_back(l.kincom.torque_Nm[k]);
        model.push_back(m.torque_Nm[k]);
      }
    ASSERT_GT(meas.size(), m.torque_Nm.size() / 2);
    const double e = models::nmse_fitness(meas, model);
    // What noise alone leaves: 0.5 N of force noise at 0.22 m (and the 0.1 N rounding of the
    // export), against the torque's variance; a factor 2 of margin.
    double mean = 0, var = 0;
    for (double x : meas) mean += x / static_cast<double>(meas.size());
    for (double x : meas) var += (x - mean) * (x - mean) / static_cast<double>(meas.size());
    const double floor = 1 - 2 * (0.5 * 0.22) * (0.5 * 0.22) / var;
    std::printf("%s: torque NMSE of the true pack %.4f (noise floor %.4f)\n", l.ex.name.c_str(), e,
                floor);
    EXPECT_GT(e, floor) << l.ex.name;
  }
}

#include "axo/ident/muscle/kincom_alignment.hpp"

TEST(Alignment, FindsEveryKinComStartOnTheMyoClock) {
  const SessionManifest m = read_session_manifest(kWearer + "/session.json");
  const auto truth = read_pack_file(kWearer + "/truth.pack.json");
  for (const auto& ex : m.exercises) {
    const KinComExport kc = read_kincom_export(ex.kincom_path);
    const MyoEmgLog emg0 = read_myo_emg(ex.emg_path.at(0));
    const MyoImuLog imu1 = read_myo_imu(ex.imu_path.at(1));
    const Alignment a = align_kincom_to_imu(kc, imu1, emg0.time_s.front(), ex.name);
    const double expected = truth["alignment_truth"][ex.name];
    std::printf("%s: offset %.4f s (truth %.4f), peak %.4f, margin %.4f\n", ex.name.c_str(),
                a.offset_s, expected, a.peak, a.margin);
    EXPECT_NEAR(a.offset_s, expected, 0.01) << ex.name;  // within one Kin-Com sample
    EXPECT_GT(a.margin, 0.01);
  }
}

TEST(Alignment, RefusesAMotionlessRecord) {
  const SessionManifest m = read_session_manifest(kWearer + "/session.json");
  const auto& ex = m.exercises.front();
  KinComExport kc = read_kincom_export(ex.kincom_path);
  for (double& a : kc.angle_rad) a = 1.0;  // the machine never moved
  const MyoImuLog imu1 = read_myo_imu(ex.imu_path.at(1));
  try {
    align_kincom_to_imu(kc, imu1, imu1.time_s.front(), "still");
    FAIL() << "accepted";
  } catch (const AlignmentError& e) {
    EXPECT_NE(std::string(e.what()).find("exercise 'still': cannot align"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("set its offset_s in the session manifest"),
              std::string::npos);
  }
}

TEST(Alignment, RejectsAMismatchedPair) {
  // flexion-2's Kin-Com record (5 repetitions, 15-120 deg) against flexion-1's forearm IMU
  // (10 repetitions, 10-130 deg, another 3 s lead-in): no lag explains it.
  const SessionManifest m = read_session_manifest(kWearer + "/session.json");
  const KinComExport kc = read_kincom_export(m.exercises[2].kincom_path);
  const MyoImuLog imu = read_myo_imu(m.exercises[0].imu_path.at(1));
  const MyoEmgLog emg = read_myo_emg(m.exercises[0].emg_path.at(0));
  try {
    const Alignment a = align_kincom_to_imu(kc, imu, emg.time_s.front(), "mismatched");
    ADD_FAILURE() << "accepted: offset " << a.offset_s << ", peak " << a.peak << ", margin "
                  << a.margin;
  } catch (const AlignmentError& e) {
    EXPECT_NE(std::string(e.what()).find("exercise 'mismatched': cannot align"), std::string::npos)
        << e.what();
  }
}
