// The muscle physics of libmodels against the golden vectors of ../shared/spec/vectors (an
// independent numpy/scipy implementation), and the equilibrium solve at the corners of the
// search bounds (docs/reference/model.md#calibration-bounds-and-constraints): finite everywhere.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "axo/models/butterworth.hpp"
#include "axo/models/emg_chain.hpp"
#include "axo/models/hill_muscle.hpp"
#include "axo/models/muscle_geometry.hpp"
#include "support/golden.hpp"

using namespace axo::models;
using axo::test::near_rel;

namespace {

HillParameters hill_from(const nlohmann::json& m) {
  return {m["C1"],      m["C2"], m["A"],    m["d"],    m["L_max_mm"], m["L_CE0_mm"], m["L_ts_mm"],
          m["F_CEmax"], m["xi"], m["S_PE"], m["S_SE"], m["phi_m"],    m["phi_v"]};
}

}  // namespace

TEST(Butterworth, EqualsScipyButter) {
  AXO_REQUIRE_SHARED("spec/vectors/butter_coefficients.json");
  const auto v =
      axo::test::read_json(axo::test::shared_dir() / "spec/vectors/butter_coefficients.json");
  int designs = 0;
  for (const auto& [name, d] : v["designs"].items()) {
    const FilterBand band = d["btype"] == "highpass" ? FilterBand::highpass : FilterBand::lowpass;
    const IirCoefficients c = butterworth(d["order"], d["fc"], d["fs"], band);
    for (std::size_t k = 0; k <= c.order; ++k) {
      // 1e-12 relative to the largest coefficient of the polynomial.
      EXPECT_NEAR(c.b[k], d["b"][k].get<double>(), 1e-12 * std::abs(d["b"][2].get<double>()))
          << name << " b" << k;
      EXPECT_NEAR(c.a[k], d["a"][k].get<double>(), 1e-12 * 4) << name << " a" << k;
    }
    ++designs;
  }
  EXPECT_EQ(designs, 6);
  EXPECT_THROW(butterworth(4, 30, 50, FilterBand::highpass),
               std::invalid_argument);  // above Nyquist
}

TEST(Butterworth, DcAndNyquistGains) {
  // Closed form: a low-pass passes DC with gain 1 and blocks Nyquist; a high-pass the reverse.
  for (double fs : {75.0, 100.0, 200.0}) {
    const IirCoefficients lp = butterworth(4, 6, fs, FilterBand::lowpass);
    const IirCoefficients hp = butterworth(4, 30, fs, FilterBand::highpass);
    double bl = 0, al = 0, bh = 0, ah = 0;
    for (std::size_t k = 0; k <= 4; ++k) {
      bl += lp.b[k];
      al += lp.a[k];
      const double s = (k % 2 ? -1.0 : 1.0);
      bh += s * hp.b[k];
      ah += s * hp.a[k];
    }
    EXPECT_NEAR(bl / al, 1.0, 1e-12);
    EXPECT_NEAR(bh / ah, 1.0, 1e-12);
  }
}

TEST(EmgChain, CausalEnvelopeMatchesTheStreamVector) {
  AXO_REQUIRE_SHARED("spec/vectors/emg_chain_stream.csv");
  const auto dir = axo::test::shared_dir() / "spec/vectors";
  const double fs = axo::test::read_json(dir / "emg_chain_params.json")["fs_used_hz"];
  const auto cols = axo::test::read_columns(dir / "emg_chain_stream.csv");
  EmgEnvelope env(fs);
  const auto& raw = cols.at("emg");
  const auto& expected = cols.at("envelope_over_128");
  double scale = 0;
  for (double e : expected) scale = std::max(scale, std::abs(e));
  for (std::size_t k = 0; k < raw.size(); ++k)
    EXPECT_NEAR(env.step(raw[k]), expected[k], 1e-9 * scale) << k;
}

TEST(EmgChain, ExcitationAndActivationMatchTheVectors) {
  AXO_REQUIRE_SHARED("spec/vectors/muscle2_activation.csv");
  const auto dir = axo::test::shared_dir() / "spec/vectors";
  const auto params = axo::test::read_json(dir / "muscle2_params.json");
  const auto in = axo::test::read_columns(dir / "muscle2_inputs.csv");
  const auto out = axo::test::read_columns(dir / "muscle2_activation.csv");
  for (const auto& m : params["muscles"]) {
    const std::string name = m["name"];
    ExcitationFilter f(m["C1"], m["C2"], m["d"]);
    EXPECT_EQ(f.delay_samples(), params["delay_samples"][name].get<std::size_t>());
    const auto& psi = in.at("psi_" + name);
    for (std::size_t k = 0; k < psi.size(); ++k) {
      const double v = f.step(psi[k]);
      EXPECT_NEAR(v, out.at("v_" + name)[k], 1e-9) << name << " " << k;
      EXPECT_NEAR(muscle_activation(v, m["A"]), out.at("a_" + name)[k], 1e-9) << name << " " << k;
    }
  }
}

TEST(EmgChain, ActivationLimitAndAdmissibility) {
  EXPECT_DOUBLE_EQ(muscle_activation(0.3, 1e-8), 0.3);   // the A -> 0 limit
  EXPECT_NEAR(muscle_activation(0.3, 1e-5), 0.3, 1e-5);  // continuous across the switch
  EXPECT_EQ(muscle_activation(2.0, 0.5), 1.0);
  EXPECT_EQ(muscle_activation(-0.1, 0.5), 0.0);
  EXPECT_TRUE(excitation_poles_admissible(-0.62, -0.55));
  EXPECT_TRUE(excitation_poles_admissible(-0.87, 0.24));
  EXPECT_FALSE(
      excitation_poles_admissible(0.42, -0.87));  // the thesis's own biceps (footnote 10.4.1)
}

class HillVectors : public ::testing::TestWithParam<std::string> {};

TEST_P(HillVectors, ForcesLengthsAndTorqueMatch) {
  const std::string geometry = GetParam();
  AXO_REQUIRE_SHARED("spec/vectors/muscle2_" + geometry + ".csv");
  const auto dir = axo::test::shared_dir() / "spec/vectors";
  const auto params = axo::test::read_json(dir / "muscle2_params.json");
  const auto in = axo::test::read_columns(dir / "muscle2_inputs.csv");
  const auto act = axo::test::read_columns(dir / "muscle2_activation.csv");
  const auto out = axo::test::read_columns(dir / ("muscle2_" + geometry + ".csv"));
  const MuscleGeometry g = parse_muscle_geometry(geometry);
  const std::size_t n = in.at("t_s").size();
  std::vector<double> total(n, 0.0);
  for (const auto& m : params["muscles"]) {
    const std::string name = m["name"];
    const Muscle id = parse_muscle(name);
    HillMuscle h(hill_from(m));
    for (std::size_t k = 0; k < n; ++k) {
      const double th = in.at("theta_e_deg")[k], ths = in.at("theta_s_deg")[k];
      const double dl = length_change_mm(id, th, ths, g);
      EXPECT_TRUE(near_rel(dl, out.at("dl_pe_" + name)[k], 1e-9)) << name << " " << k;
      EXPECT_TRUE(near_rel(moment_arm_mm(id, th), out.at("r_" + name)[k], 1e-9))
          << name << " " << k;
      const HillSample s = h.step(act.at("a_" + name)[k], dl);
      EXPECT_TRUE(near_rel(s.dl_CE_mm, out.at("dl_ce_" + name)[k], 1e-6)) << name << " " << k;
      EXPECT_TRUE(near_rel(s.F_PE_N, out.at("F_PE_" + name)[k], 1e-6)) << name << " " << k;
      EXPECT_TRUE(near_rel(s.F_CE_N, out.at("F_CE_" + name)[k], 1e-6)) << name << " " << k;
      const double tau = s.F_N * moment_arm_mm(id, th) / 1000.0;
      EXPECT_TRUE(near_rel(tau, out.at("torque_" + name)[k], 1e-6)) << name << " " << k;
      total[k] += tau;
    }
  }
  for (std::size_t k = 0; k < n; ++k)
    EXPECT_TRUE(near_rel(total[k], out.at("torque_total")[k], 1e-6)) << k;
}

INSTANTIATE_TEST_SUITE_P(Golden, HillVectors, ::testing::Values("excursion", "pigeon-table"),
                         [](const auto& info) {
                           return info.param == "excursion" ? std::string("excursion")
                                                            : std::string("pigeon_table");
                         });

TEST(HillMuscle, FiniteAtEveryCornerOfTheSearchBounds) {
  // docs/reference/model.md#calibration-bounds-and-constraints bounds; L_max > L_CE0 + L_ts is a
  // constraint, so corners violating it are refused by the constructor rather than evaluated.
  const double lo[13] = {-1, -1, 0.01, 0.01, 200, 100, 100, 500, 0.5, 1, 1, 0.1, 0.1};
  const double hi[13] = {1, 1, 1, 0.1, 900, 400, 400, 10000, 1, 20, 20, 1, 1};
  int evaluated = 0;
  for (int corner = 0; corner < (1 << 9); ++corner) {
    // Corners over the 9 parameters the Hill element uses (L_max .. phi_v).
    double x[13];
    for (int k = 0; k < 13; ++k) x[k] = lo[k];
    for (int b = 0; b < 9; ++b) x[4 + b] = (corner >> b) & 1 ? hi[4 + b] : lo[4 + b];
    const HillParameters p{0,    0,    0.5,  0.05,  x[4],  x[5], x[6],
                           x[7], x[8], x[9], x[10], x[11], x[12]};
    if (!(p.L_max_mm > p.L_CE0_mm + p.L_ts_mm)) {
      EXPECT_THROW(HillMuscle{p}, std::invalid_argument);
      continue;
    }
    for (Muscle m : {Muscle::biceps, Muscle::triceps}) {
      for (MuscleGeometry g : {MuscleGeometry::excursion, MuscleGeometry::pigeon_table}) {
        HillMuscle h(p);
        for (int k = 0; k < 60; ++k) {
          const double th = 75 + 75 * std::sin(0.3 * k),
                       a = k % 3 == 0 ? 1.0 : 0.5 * (1 + std::cos(k));
          const HillSample s = h.step(a, length_change_mm(m, th, 20.0 * (k % 2), g));
          ASSERT_TRUE(std::isfinite(s.F_N) && std::isfinite(s.dl_CE_mm)) << corner << " " << k;
        }
      }
    }
    ++evaluated;
  }
  EXPECT_GT(evaluated, 100);
}

TEST(MuscleGeometry, ExcursionIsTheIntegralOfTheMomentArm) {
  // r = -dl/dtheta (in mm per radian): check by central differences.
  for (Muscle m : {Muscle::biceps, Muscle::brachialis, Muscle::brachioradialis, Muscle::triceps})
    for (double th : {5.0, 60.0, 120.0, 145.0}) {
      const double h = 1e-4;
      const double dl = (length_change_mm(m, th + h, 0, MuscleGeometry::excursion) -
                         length_change_mm(m, th - h, 0, MuscleGeometry::excursion)) /
                        (2 * h);
      EXPECT_NEAR(-dl * 180 / std::numbers::pi, moment_arm_mm(m, th), 1e-6)
          << to_string(m) << " " << th;
    }
}

TEST(EmgChain, ExcitationFilterHasUnitDcGain) {
  // A constant psi settles to the same constant v for admissible poles (alpha = 1 + beta1 + beta2).
  for (const auto& [c1, c2] :
       {std::pair{-0.62, -0.55}, std::pair{-0.87, 0.24}, std::pair{-0.06, -0.59}}) {
    ExcitationFilter f(c1, c2, 0.03);
    double v = 0;
    for (int k = 0; k < 2000; ++k) v = f.step(0.4);
    EXPECT_NEAR(v, 0.4, 1e-12) << c1 << " " << c2;
  }
}
