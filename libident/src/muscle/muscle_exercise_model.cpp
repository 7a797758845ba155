#include "axo/ident/muscle/muscle_exercise_model.hpp"

#include <cmath>
#include <stdexcept>

#include "axo/runtime/torque_estimator.hpp"

namespace axo::ident {

ExerciseGrid exercise_grid(const std::vector<std::pair<int, int>>& channels, double emg_rate_Hz,
                           const std::array<EmgStream, 2>& bands, double kincom_start_s,
                           const std::vector<double>& elbow_deg, double Ts) {
  if (elbow_deg.empty()) throw std::invalid_argument("exercise_grid: no Kin-Com samples");
  const std::size_t M = channels.size();
  // Per band, the envelope of each muscle on it, run over the whole record from zero state.
  std::array<std::vector<std::array<double, models::kMaxMuscles>>, 2> env;
  double first = INFINITY;
  for (int b = 0; b < 2; ++b) {
    const EmgStream& s = bands[b];
    if (!s.time_s.empty()) first = std::min(first, s.time_s.front());
    std::array<std::optional<models::EmgEnvelope>, models::kMaxMuscles> f;
    for (std::size_t m = 0; m < M; ++m)
      if (channels[m].first == b) f[m].emplace(emg_rate_Hz);
    env[b].resize(s.time_s.size());
    for (std::size_t k = 0; k < s.time_s.size(); ++k)
      for (std::size_t m = 0; m < M; ++m)
        env[b][k][m] =
            f[m] ? f[m]->step(static_cast<double>(s.pod[k][channels[m].second - 1])) : 0.0;
  }
  if (!std::isfinite(first)) throw std::invalid_argument("exercise_grid: no EMG samples");
  // The grid: Kin-Com instants, extended back over the lead-in to the first EMG sample.
  const long lead = static_cast<long>(std::floor((kincom_start_s - first) / Ts));
  std::array<std::size_t, 2> next{0, 0};
  std::array<double, models::kMaxMuscles> psi{};
  ExerciseGrid g;
  g.window_start = static_cast<std::size_t>(std::max(0L, lead));
  for (long j = -std::max(0L, lead); j < static_cast<long>(elbow_deg.size()); ++j) {
    const double t = kincom_start_s + static_cast<double>(j) * Ts;
    for (int b = 0; b < 2; ++b) {
      while (next[b] < bands[b].time_s.size() && bands[b].time_s[next[b]] <= t) ++next[b];
      if (next[b] > 0)
        for (std::size_t m = 0; m < M; ++m)
          if (channels[m].first == b) psi[m] = env[b][next[b] - 1][m];
    }
    g.psi.push_back(psi);
    g.elbow_deg.push_back(elbow_deg[j < 0 ? 0 : static_cast<std::size_t>(j)]);
  }
  return g;
}

ExerciseModelOutput simulate_exercise_torque(const runtime::MuscleRuntimeConfig& config,
                                             const std::array<EmgStream, 2>& bands,
                                             double kincom_start_s,
                                             const std::vector<double>& elbow_deg,
                                             double shoulder_deg) {
  const double Ts = 1.0 / config.torque_rate_Hz;
  std::vector<std::pair<int, int>> channels;
  std::vector<models::MuscleSpec> specs;
  for (const auto& m : config.muscles) {
    channels.emplace_back(m.band, m.pod);
    specs.push_back(m.spec);
  }
  const ExerciseGrid g =
      exercise_grid(channels, config.emg_rate_Hz, bands, kincom_start_s, elbow_deg, Ts);
  models::MuscleTorqueModel model(specs, config.geometry, Ts);
  ExerciseModelOutput out;
  for (std::size_t j = 0; j < g.psi.size(); ++j) {
    const double tau = model.step(g.psi[j], g.elbow_deg[j], shoulder_deg);
    if (j < g.window_start) continue;
    out.torque_Nm.push_back(tau);
    out.psi.push_back(g.psi[j]);
    std::array<double, models::kMaxMuscles> a{};
    for (std::size_t m = 0; m < config.muscles.size(); ++m) a[m] = model.activation(m);
    out.activation.push_back(a);
  }
  return out;
}

}  // namespace axo::ident
