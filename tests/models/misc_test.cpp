// NMSE, the driver filter and pack checksums against closed forms and published test vectors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "axo/models/driver_velocity_filter.hpp"
#include "axo/models/nmse.hpp"
#include "axo/models/pack/pack_checksum.hpp"

using namespace axo::models;

TEST(Nmse, ClosedForms) {
  const std::vector<double> x{1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(nmse_fitness(x, x), 1.0);
  const std::vector<double> mean(4, 2.5);
  EXPECT_DOUBLE_EQ(nmse_fitness(x, mean), 0.0);
  // ||x - xh||^2 = 4 * 0.25 = 1, ||x - mean||^2 = 5  =>  E = 0.8
  const std::vector<double> off{1.5, 2.5, 3.5, 4.5};
  EXPECT_DOUBLE_EQ(nmse_fitness(x, off), 0.8);
  const std::vector<double> neg{4, 3, 2, 1};  // worse than the mean: negative
  EXPECT_DOUBLE_EQ(nmse_fitness(x, neg), 1.0 - 20.0 / 5.0);
}

TEST(Nmse, PooledConcatenatesRecords) {
  const std::vector<double> a{0, 1}, b{2, 3}, ah{0, 1.5}, bh{2, 3};
  const std::vector<double> all{0, 1, 2, 3}, allh{0, 1.5, 2, 3};
  EXPECT_DOUBLE_EQ(nmse_fitness_pooled({a, b}, {ah, bh}), nmse_fitness(all, allh));
}

TEST(Nmse, RefusesUndefinedCases) {
  const std::vector<double> c{2, 2, 2}, d{1, 2, 3}, e{1, 2};
  EXPECT_THROW(nmse_fitness(c, d), std::invalid_argument);
  EXPECT_THROW(nmse_fitness(d, e), std::invalid_argument);
  EXPECT_THROW(nmse_fitness({}, {}), std::invalid_argument);
}

TEST(DriverFilter, StepResponseAndRampAreExact) {
  const double tau = driver_velocity_filter_time_constant_s();
  EXPECT_NEAR(tau, 1.0 / (2 * std::numbers::pi * 5), 1e-15);
  // Constant input: y -> u exponentially.
  EXPECT_NEAR(driver_velocity_filter_step_foh(0.0, 1.0, 1.0, 0.01, tau), 1 - std::exp(-0.01 / tau),
              1e-15);
  // Ramp u = r t from rest at its own steady lag: y(t) = r (t - tau (1 - e^{-t/tau})).
  const double r = 3.0;
  double y = 0.0;
  double t = 0.0;
  for (double h : {0.009, 0.011, 0.01, 0.007, 0.021}) {
    y = driver_velocity_filter_step_foh(y, r * t, r * (t + h), h, tau);
    t += h;
    EXPECT_NEAR(y, r * (t - tau * (1 - std::exp(-t / tau))), 1e-14);
  }
}

TEST(PackChecksum, Sha256KnownAnswers) {
  // FIPS 180-2 test vectors.
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(PackChecksum, CanonicalFormSortsKeysDropsChecksumAndDetectsTampering) {
  nlohmann::json p = {{"version", 1}, {"format", "axo-pack"}, {"parameters", {{"k_t", 0.0764}}}};
  EXPECT_EQ(canonical_pack_text(p),
            R"({"format":"axo-pack","parameters":{"k_t":0.0764},"version":1})");
  const nlohmann::json sealed = seal_pack(p);
  EXPECT_EQ(sealed["checksum"], "sha256:" + sha256_hex(canonical_pack_text(p)));
  EXPECT_TRUE(pack_checksum_matches(sealed));
  nlohmann::json tampered = sealed;
  tampered["parameters"]["k_t"] = 0.0765;
  EXPECT_FALSE(pack_checksum_matches(tampered));
  EXPECT_FALSE(pack_checksum_matches(p));  // no checksum at all
}
