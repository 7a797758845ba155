#include "axo/ident/muscle/muscle_pack.hpp"

#include <cmath>
#include <cstdio>

#include "axo/ident/base/pack_quality.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/muscle/kincom_zero_readings.hpp"
#include "axo/ident/muscle/muscle_polish.hpp"
#include "axo/models/hill_parameter_table.hpp"
#include "axo/models/nmse.hpp"
#include "axo/models/pack/muscle_parameters.hpp"

namespace axo::ident {

namespace {

/// The muscles' parameters at the best point, and which of them sit on a bound.
models::MuscleSetParameters best_parameters(const ReferenceMuscleObjective& problem,
                                            const StartResult& best, nlohmann::json& at_bound) {
  const auto& setup = problem.data().setup;
  const auto lo = problem.lower(), hi = problem.upper();
  models::MuscleSetParameters parameters;
  parameters.model = setup.model;
  parameters.emg_mode = setup.thesis_emg_mode ? "thesis" : "causal";
  parameters.emg_rate_Hz = problem.data().emg_rate_Hz;
  parameters.geometry = setup.geometry;
  at_bound = nlohmann::json::array();
  for (std::size_t m = 0; m < setup.muscles.size(); ++m) {
    const std::string name = models::to_string(setup.muscles[m]);
    parameters.muscles.push_back(
        {{setup.muscles[m],
          models::hill_parameters_from(&best.x[models::hill_index(m, models::HillParameter::C1)])},
         setup.channel[m].first,
         setup.channel[m].second});
    for (const models::HillParameterInfo& f : models::kHillParameterTable) {
      const std::size_t i = models::hill_index(m, f.id);
      const double tol = 1e-6 * (hi[i] - lo[i]);
      if (best.x[i] - lo[i] <= tol || hi[i] - best.x[i] <= tol)
        at_bound.push_back({{"name", name + "." + f.name},
                            {"bound", best.x[i] - lo[i] <= tol ? "lower" : "upper"},
                            {"value", best.x[i] - lo[i] <= tol ? lo[i] : hi[i]}});
    }
  }
  return parameters;
}

/// Each parameter's spread over the feasible starts: how well the data pin it down.
nlohmann::json spread_over_starts(const MuscleModelSetup& setup, const CalibrationRun& run) {
  nlohmann::json spread = nlohmann::json::object();
  for (std::size_t m = 0; m < setup.muscles.size(); ++m)
    for (const models::HillParameterInfo& f : models::kHillParameterTable) {
      const std::size_t i = models::hill_index(m, f.id);
      double mean = 0, var = 0;
      int n = 0;
      for (const auto& r : run.starts)
        if (r.best.violation <= 0) {
          mean += r.x[i];
          ++n;
        }
      if (n < 2) continue;
      mean /= n;
      for (const auto& r : run.starts)
        if (r.best.violation <= 0) var += (r.x[i] - mean) * (r.x[i] - mean);
      spread[std::string(models::to_string(setup.muscles[m])) + "." + f.name] =
          std::sqrt(var / (n - 1));
    }
  return spread;
}

/// The fit or the validation exercises' NMSE at the best point, pooled and per record.
nlohmann::json exercise_scores(const ReferenceMuscleObjective& problem, const StartResult& best,
                               bool fit) {
  nlohmann::json recs = nlohmann::json::array();
  std::vector<std::vector<double>> model;
  std::vector<std::span<const double>> ms, hs;
  for (const auto& e : problem.data().exercises)
    if (e.fit == fit) model.push_back(problem.torque(best.x, e));
  std::size_t k = 0;
  for (const auto& e : problem.data().exercises) {
    if (e.fit != fit) continue;
    recs.push_back({{"name", e.name}, {"nmse", models::nmse_fitness(e.torque_Nm, model[k])}});
    ms.emplace_back(e.torque_Nm);
    hs.emplace_back(model[k]);
    ++k;
  }
  return nlohmann::json{
      {"nmse", recs.empty() ? nlohmann::json(nullptr)
                            : nlohmann::json(models::nmse_fitness_pooled(ms, hs))},
      {"records", recs}};
}

nlohmann::json alignment_record(const ReferenceMuscleObjective& problem) {
  nlohmann::json alignment = nlohmann::json::object();
  for (const auto& e : problem.data().exercises) {
    alignment[e.name] = {{"offset_s", e.alignment.offset_s},
                         {"source", e.offset_from_manifest ? "manifest" : "cross-correlation"}};
    if (!e.offset_from_manifest) {
      alignment[e.name]["peak"] = e.alignment.peak;
      alignment[e.name]["margin"] = e.alignment.margin;
    }
  }
  return alignment;
}

nlohmann::json convergence_record(const StartResult& best) {
  nlohmann::json convergence = nlohmann::json::array();
  for (std::size_t g = 0; g < best.convergence.size(); ++g) {
    if (!std::isfinite(best.convergence[g])) continue;  // no feasible point yet
    // Every algorithm records the evaluations spent at each entry (optimizer.hpp).
    convergence.push_back({{"evaluations", best.convergence_evaluations.at(g)},
                           {"best_objective", best.convergence[g]}});
  }
  return convergence;
}

/// Uncertainty at the best point (methods ending in the LM polish): marginal and conditional
/// standard errors from the range-scaled Jacobian, and which parameters the data do not pin down
/// (muscle_polish.hpp).
struct PackUncertainty {
  nlohmann::json std_error = nlohmann::json::object(), conditional = nlohmann::json::object(),
                 correlated = nlohmann::json::array(), poorly = nlohmann::json::array();
  bool have_errors = false;
};

PackUncertainty pack_uncertainty(const FastMuscleObjective& fast, const MuscleModelSetup& setup,
                                 const StartResult& best, const CalibrationRunSettings& s) {
  PackUncertainty out;
  if (!method_polishes(s) || best.best.violation > 0) return out;
  const MuscleUncertainty u = muscle_uncertainty(fast, setup, best.x, s.threads);
  for (std::size_t j = 0; j < u.names.size(); ++j) {
    if (u.conditional_se[j]) out.conditional[u.names[j]] = *u.conditional_se[j];
    if (u.marginal_se[j] && u.identifiable[j]) {
      out.std_error[u.names[j]] = *u.marginal_se[j];
      out.have_errors = true;
    }
    if (u.marginal_se[j] && !u.identifiable[j]) out.poorly.push_back(u.names[j]);
  }
  for (const auto& [a, b] : u.strongly_correlated) out.correlated.push_back({a, b});
  return out;
}

nlohmann::json pack_notes(const CalibrationRun& run, const CalibrationRunSettings& s,
                          const StartResult& best, const PackUncertainty& unc,
                          const nlohmann::json& at_bound) {
  const nlohmann::json& correlated = unc.correlated;
  nlohmann::json notes = {
      "calibrated with " + method_description(s) + ", " + std::to_string(run.starts.size()) +
          " starts; the best start by Deb's rules",
      unc.have_errors
          ? "std_error: marginal standard errors at the best point from the Jacobian (residual "
            "variance inflated for lag-1 autocorrelation); conditional_std_error holds the others "
            "fixed; poorly_identifiable lists parameters whose marginal error exceeds half their "
            "search range (no std_error for them); the delays d (integers of grid samples) and "
            "parameters on a bound are held"
          : "no standard errors: the optimizer gives none; spread_over_starts is the standard "
            "deviation of each parameter over the feasible starts",
      "bounds and constraints of docs/reference/model.md#calibration-bounds-and-constraints (the "
      "authors' search bounds, not physiology)"};
  if (!correlated.empty())
    notes.push_back(
        "strongly_correlated lists parameter pairs correlated beyond +-0.99: only a "
        "combination of each pair is determined by the data");
  if (!at_bound.empty())
    notes.push_back(
        "some parameters sit on a bound (see at_bound): their values are limits, not estimates");
  if (!s.cmaes.initial_mean.empty() && s.method == "cmaes-lm")
    notes.push_back(
        "the CMA-ES's first start began at a population prior of earlier wearers' packs (the "
        "prior packs are among the inputs; optimizer.cmaes_start holds its mean and steps); the "
        "objective was not changed by it");
  if (best.best.violation > 0)
    notes.push_back("NO FEASIBLE START: the best point violates the constraints");
  return notes;
}

/// Where the Kin-Com read zero (kincom_zero_readings.hpp): how much of the objective they make.
nlohmann::json zero_readings_record(const FastMuscleObjective& fast, const StartResult& best,
                                    nlohmann::json& notes) {
  nlohmann::json zero_readings = nullptr;
  if (best.best.violation <= 0) {
    const ZeroReadingSplit z = split_at_zero_readings(fast, best.x);
    zero_readings = {{"fit_samples", z.samples},
                     {"zero_samples", z.zero_samples},
                     {"fraction", z.zero_fraction()},
                     {"fit_mse_at_zeros_Nm2", z.zero_part_Nm2},
                     {"fit_mse_where_read_Nm2", z.read_mse_Nm2}};
    if (z.zero_samples > 0) {
      char text[512];
      std::snprintf(text, sizeof text,
                    "kincom_zero_readings: the Kin-Com read 0 N on %.1f %% of the fit samples "
                    "(the wearer did not push the pad); the objective compares the model's torque "
                    "with 0 there, %.4g of its %.4g N^2 m^2; where the Kin-Com read, the MSE is "
                    "%.4g N^2 m^2",
                    100 * z.zero_fraction(), z.zero_part_Nm2, z.mse_Nm2, z.read_mse_Nm2);
      notes.push_back(text);
      if (z.zero_part_Nm2 > 0.5 * z.mse_Nm2)
        notes.push_back(
            "most of the objective comes from the zero readings: the fit may bend the model "
            "towards those zeros rather than fit the samples the Kin-Com read "
            "(docs/reference/muscle-calibration.md#zero-readings)");
    }
  }
  return zero_readings;
}

}  // namespace

nlohmann::json muscle_pack(const ReferenceMuscleObjective& problem, const CalibrationRun& run,
                           const CalibrationRunSettings& s, const Provenance& prov) {
  const StartResult& best = run.starts.at(run.best);
  const auto& setup = problem.data().setup;
  nlohmann::json at_bound;
  const models::MuscleSetParameters parameters = best_parameters(problem, best, at_bound);
  const FastMuscleObjective fast(problem.data());  // the uncertainty's and the zero readings'
  const PackUncertainty unc = pack_uncertainty(fast, setup, best, s);
  nlohmann::json notes = pack_notes(run, s, best, unc, at_bound);
  const nlohmann::json zero_readings = zero_readings_record(fast, best, notes);
  return models::seal(pack_envelope(prov, models::PackKind::muscle),
                      with_quality({{"parameters", models::to_json(parameters)},
                                    {"std_error", unc.std_error},
                                    {"conditional_std_error", unc.conditional},
                                    {"poorly_identifiable", unc.poorly},
                                    {"strongly_correlated", unc.correlated},
                                    {"spread_over_starts", spread_over_starts(setup, run)},
                                    {"at_bound", at_bound},
                                    {"objective_mse_Nm2", best.best.objective},
                                    {"kincom_zero_readings", zero_readings},
                                    {"fit", exercise_scores(problem, best, true)},
                                    {"validation", exercise_scores(problem, best, false)},
                                    {"alignment", alignment_record(problem)},
                                    {"convergence", convergence_record(best)},
                                    {"optimizer", optimizer_record(s)},
                                    {"notes", notes}},
                                   models::PackKind::muscle));
}

}  // namespace axo::ident
