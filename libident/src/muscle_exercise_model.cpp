#include "axo/ident/muscle_exercise_model.hpp"

#include <cmath>
#include <stdexcept>

#include "axo/runtime/torque_estimator.hpp"

namespace axo::ident {

ExerciseModelOutput simulate_exercise_torque(const runtime::MuscleRuntimeConfig& config,
                                             const std::array<EmgStream, 2>& bands,
                                             double kincom_start_s,
                                             const std::vector<double>& elbow_deg,
                                             double shoulder_deg) {
  if (elbow_deg.empty())
    throw std::invalid_argument("simulate_exercise_torque: no Kin-Com samples");
  const double Ts = 1.0 / config.torque_rate_Hz;
  // Per band, the envelope of each muscle on it, run over the whole record from zero state.
  std::array<std::vector<std::array<double, models::kMaxMuscles>>, 2> env;
  double first = INFINITY;
  for (int b = 0; b < 2; ++b) {
    const EmgStream& s = bands[b];
    if (!s.time_s.empty()) first = std::min(first, s.time_s.front());
    std::array<std::optional<models::EmgEnvelope>, models::kMaxMuscles> f;
    for (std::size_t m = 0; m < config.muscles.size(); ++m)
      if (config.muscles[m].band == b) f[m].emplace(config.emg_rate_Hz);
    env[b].resize(s.time_s.size());
    for (std::size_t k = 0; k < s.time_s.size(); ++k)
      for (std::size_t m = 0; m < config.muscles.size(); ++m)
        env[b][k][m] =
            f[m] ? f[m]->step(static_cast<double>(s.pod[k][config.muscles[m].pod - 1])) : 0.0;
  }
  if (!std::isfinite(first))
    throw std::invalid_argument("simulate_exercise_torque: no EMG samples");
  std::vector<models::MuscleSpec> specs;
  for (const auto& m : config.muscles) specs.push_back(m.spec);
  models::MuscleTorqueModel model(specs, config.geometry, Ts);

  // The grid: Kin-Com instants, extended back over the lead-in to the first EMG sample.
  const long lead = static_cast<long>(std::floor((kincom_start_s - first) / Ts));
  std::array<std::size_t, 2> next{0, 0};
  std::array<double, models::kMaxMuscles> psi{};
  ExerciseModelOutput out;
  for (long j = -lead; j < static_cast<long>(elbow_deg.size()); ++j) {
    const double t = kincom_start_s + static_cast<double>(j) * Ts;
    for (int b = 0; b < 2; ++b) {
      while (next[b] < bands[b].time_s.size() && bands[b].time_s[next[b]] <= t) ++next[b];
      if (next[b] > 0)
        for (std::size_t m = 0; m < config.muscles.size(); ++m)
          if (config.muscles[m].band == b) psi[m] = env[b][next[b] - 1][m];
    }
    const double angle = elbow_deg[j < 0 ? 0 : static_cast<std::size_t>(j)];
    const double tau = model.step(psi, angle, shoulder_deg);
    if (j < 0) continue;
    out.torque_Nm.push_back(tau);
    out.psi.push_back(psi);
    std::array<double, models::kMaxMuscles> a{};
    for (std::size_t m = 0; m < config.muscles.size(); ++m) a[m] = model.activation(m);
    out.activation.push_back(a);
  }
  return out;
}

}  // namespace axo::ident
