#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "axo/arm/arm_log_format.hpp"
#include "axo/ident/run/interrupt.hpp"
#include "axo/ident/scenarios/controller_scenarios.hpp"
#include "axo/ident/scenarios/scenario_table.hpp"
#include "axo/ident/sim/sim_arm_link.hpp"
#include "axo/ident/synth/simulated_wearer.hpp"
#include "axo/models/nmse.hpp"

namespace axo::ident {

namespace fs = std::filesystem;

namespace {

constexpr double kTick_s = 0.005;

/// What the plant went through, sample by sample (one per plant step, the true state).
struct PlantTrace {
  std::vector<double> time_s;
  std::array<std::vector<double>, 2> theta_rad;
  std::vector<double> wearer_torque_Nm, load_torque_Nm, intent_rad;
};

JointFigures figures(const std::vector<double>& t, const std::vector<double>& theta, double target,
                     double travel, double window_start, double window_end) {
  JointFigures f;
  f.target_rad = target;
  const double band = 0.02 * std::abs(travel);
  const double sign = travel >= 0 ? 1.0 : -1.0;
  double peak = -1e300, last_out = window_start, sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < window_start || t[k] > window_end) continue;
    peak = std::max(peak, sign * (theta[k] - target));
    if (std::abs(theta[k] - target) > band) last_out = t[k];
    if (t[k] >= window_end - 0.5) {
      sum += theta[k];
      ++n;
    }
  }
  f.overshoot_rad = std::max(0.0, peak);
  f.settling_time_s = last_out - window_start;
  f.steady_state_error_rad = n ? std::abs(target - sum / n) : NAN;
  return f;
}

/// axo-arm's own loop closed against the simulated arm (and wearer), the trace recorded.
arm::ArmRunResult run_closed_loop(const arm::LoadedPacks& packs, const ControllerScenarioOptions& o,
                                  const ScenarioPlan& plan, PlantTrace& trace) {
  models::ArmModel<double> truth = with_mismatch(packs.arm->model, o.mismatch);
  truth.links = with_hand_load(truth.links, plan.load_kg);
  std::unique_ptr<SimulatedWearer> wearer;
  if (plan.has_wearer) wearer = std::make_unique<SimulatedWearer>(o.wearer, o.seed);
  SimArmLinkOptions so;
  so.period_s = kTick_s;
  so.paced = false;
  so.human_torque = [&](double t, const ArmState& s) {
    if (stop_requested()) arm::request_arm_stop();  // Ctrl-C: the loop ends within one tick
    trace.time_s.push_back(t);
    trace.theta_rad[0].push_back(s.theta_rad[0]);
    trace.theta_rad[1].push_back(s.theta_rad[1]);
    const double lever = truth.links.link[1].length_m;
    trace.load_torque_Nm.push_back(plan.load_kg * truth.links.gravity_m_s2 * lever *
                                   std::sin(s.theta_rad[0] + s.theta_rad[1]));
    double tau = 0;
    if (wearer) {
      const runtime::ReferenceSample r = plan.intent.at(t);
      trace.intent_rad.push_back(r.theta_rad);
      tau = wearer->advance(t, s, r.theta_rad, r.dtheta_rad_s);
    }
    trace.wearer_torque_Nm.push_back(tau);
    return tau;
  };
  ArmPlantOptions po;
  po.current_lag_s = o.current_lag_s;
  SimArmLink link(std::make_unique<ArmPlant>(truth, plan.initial, po), so);

  arm::ArmProgramOptions ao;
  ao.mode = plan.has_wearer ? arm::ArmMode::admittance : arm::ArmMode::trajectory;
  ao.trajectory = plan.trajectory.get();
  ao.duration_s = plan.duration_s;
  ao.undo_velocity_filter = o.undo_velocity_filter;
  ao.log_dir = o.log_dir;
  ao.gains.current_lead_s = o.current_lead_s;
  ao.silence_timeout_s = 1e9;  // unpaced: wall-clock silence means nothing here
  if (wearer)
    ao.emg_feed = [&](double, const std::function<void(const arm::EmgRow&)>& sink) {
      wearer->drain(sink);
    };
  arm::clear_arm_requests();
  arm::ArmRunResult run = arm::run_arm(link, arm::PackPaths{}, packs, ao);
  throw_if_stop_requested();
  return run;
}

/// The run's own log read back (references, estimated torque and currents per enabled tick),
/// each tick paired with the plant sample it measured.
void read_run_log(const ControllerScenarioOptions& o, const ScenarioPlan& plan,
                  const PlantTrace& trace, ControllerScenarioResult& res) {
  std::ifstream in(fs::path(o.log_dir) / "arm.log");
  std::string line;
  std::size_t row = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    arm::ArmLogRecord r;
    std::string err;
    if (!arm::parse_arm_log_row(line, r, &err))
      throw std::runtime_error(o.log_dir + "/arm.log: " + err);
    const std::size_t k = row + 1;  // the plant sample this tick measured
    ++row;
    if (k >= trace.time_s.size() || !r.enabled) continue;
    res.time_s.push_back(trace.time_s[k]);
    for (int j = 0; j < 2; ++j) {
      res.theta_rad[j].push_back(trace.theta_rad[j][k]);
      res.current_A[j].push_back(r.joint[j].current_cmd_A);
    }
    if (plan.has_wearer) {
      res.reference_rad[0].push_back(plan.initial.theta_rad[0]);
      res.reference_rad[1].push_back(trace.intent_rad[k]);
    } else {
      res.reference_rad[0].push_back(r.joint[0].theta_ref_rad);
      res.reference_rad[1].push_back(r.joint[1].theta_ref_rad);
    }
    res.wearer_torque_Nm.push_back(trace.wearer_torque_Nm[k]);
    res.estimated_torque_Nm.push_back(r.human_torque_Nm);
    res.load_torque_Nm.push_back(trace.load_torque_Nm[k]);
  }
  if (res.time_s.empty()) throw std::runtime_error("the scenario ran no controller tick");
}

/// The joints' figures, the estimator's NMSE (wearer scenarios) and the load share (load).
void score(const ScenarioPlan& plan, ControllerScenario scenario, ControllerScenarioResult& res) {
  if (plan.has_wearer) {
    res.joint[0] = figures(res.time_s, res.theta_rad[0], plan.initial.theta_rad[0], 1.0,
                           plan.move_start_s, plan.hold_end_s);
    res.joint[0].overshoot_rad = NAN;  // a hold has no overshoot to speak of
    res.joint[1] = figures(res.time_s, res.theta_rad[1], plan.target_rad, plan.travel_rad,
                           plan.move_start_s, plan.hold_end_s);
    std::vector<double> est, tru;
    for (std::size_t k = 0; k < res.time_s.size(); ++k)
      if (res.time_s[k] > 0.5) {
        est.push_back(res.estimated_torque_Nm[k]);
        tru.push_back(res.wearer_torque_Nm[k]);
      }
    res.estimator_nmse = models::nmse_fitness(tru, est);
  } else {
    for (int j = 0; j < 2; ++j)
      res.joint[j] = figures(res.time_s, res.theta_rad[j], plan.target_rad, plan.travel_rad,
                             plan.move_start_s, plan.hold_end_s);
  }
  if (scenario == ControllerScenario::load) {
    double tw = 0, tl = 0;
    int n = 0;
    for (std::size_t k = 0; k < res.time_s.size(); ++k)
      if (res.time_s[k] >= plan.hold_end_s - 4.0) {
        tw += res.wearer_torque_Nm[k];
        tl += res.load_torque_Nm[k];
        ++n;
      }
    if (n > 0 && tl > 0) res.load_share = 1.0 - tw / tl;
    res.notes.push_back(
        "load share = 1 - wearer torque / load torque, both averaged over the hold's last 4 s");
  }
}

}  // namespace

ControllerScenarioResult run_controller_scenario(const arm::LoadedPacks& packs,
                                                 const ControllerScenarioOptions& o) {
  if (!packs.arm) throw std::invalid_argument("run_controller_scenario: no arm pack");
  const ScenarioPlan plan = scenario_plan(o);
  if (plan.has_wearer && (!packs.muscle || !o.wearer))
    throw std::invalid_argument(std::string("scenario ") + to_string(o.scenario) +
                                " needs a muscle pack and a simulated wearer");
  ControllerScenarioResult res;
  res.scenario = o.scenario;
  res.mismatch = o.mismatch;
  PlantTrace trace;
  res.run = run_closed_loop(packs, o, plan, trace);
  read_run_log(o, plan, trace, res);
  score(plan, o.scenario, res);
  return res;
}

}  // namespace axo::ident
