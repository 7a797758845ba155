#include "axo/ident/sim/controller_scenarios.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "axo/arm/arm_log_format.hpp"
#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/run/interrupt.hpp"
#include "axo/ident/sim/sim_arm_link.hpp"
#include "axo/ident/synth/simulated_wearer.hpp"
#include "axo/ident/validate/svg_plot.hpp"
#include "axo/models/nmse.hpp"
#include "axo/runtime/reference_generators.hpp"

namespace axo::ident {

namespace fs = std::filesystem;

ControllerScenario parse_controller_scenario(const std::string& s) {
  if (s == "trajectory") return ControllerScenario::trajectory;
  if (s == "admittance") return ControllerScenario::admittance;
  if (s == "load") return ControllerScenario::load;
  throw std::invalid_argument("scenario '" + s + "': expected trajectory, admittance or load");
}

const char* to_string(ControllerScenario s) {
  switch (s) {
    case ControllerScenario::trajectory:
      return "trajectory";
    case ControllerScenario::admittance:
      return "admittance";
    case ControllerScenario::load:
      return "load";
  }
  return "?";
}

namespace {

constexpr double kTick_s = 0.005;

/// The wearer's intent: piecewise rest-to-rest moves (bang-bang jerk) between holds.
struct Intent {
  struct Move {
    double start_s, duration_s, from_rad, to_rad;
  };
  double initial_rad;
  std::vector<Move> moves;
  runtime::ReferenceSample at(double t) const {
    runtime::ReferenceSample r{initial_rad, 0.0, 0.0};
    for (const Move& m : moves) {
      if (t < m.start_s) break;
      if (t >= m.start_s + m.duration_s) {
        r = {m.to_rad, 0.0, 0.0};
        continue;
      }
      return runtime::BangBangJerkTrajectory(m.from_rad, m.to_rad, m.duration_s).at(t - m.start_s);
    }
    return r;
  }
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

}  // namespace

ControllerScenarioResult run_controller_scenario(const arm::LoadedPacks& packs,
                                                 const ControllerScenarioOptions& o) {
  if (!packs.arm) throw std::invalid_argument("run_controller_scenario: no arm pack");
  ControllerScenarioResult res;
  res.scenario = o.scenario;
  res.mismatch = o.mismatch;
  const bool upper = o.scenario != ControllerScenario::trajectory;
  if (upper && (!packs.muscle || !o.wearer))
    throw std::invalid_argument(std::string("scenario ") + to_string(o.scenario) +
                                " needs a muscle pack and a simulated wearer");

  models::ArmModel<double> truth = with_mismatch(packs.arm->model, o.mismatch);
  const double load = o.scenario == ControllerScenario::load ? o.load_kg : 0.0;
  truth.links = with_hand_load(truth.links, load);
  ArmState init;
  Intent intent{0.3, {}};
  double duration = 0, hold_end = 0, move_start = 0, target = 0, travel = 0;
  std::unique_ptr<arm::JointTrajectory> traj;
  switch (o.scenario) {
    case ControllerScenario::trajectory: {
      init.theta_rad = {0.0, 0.0};
      std::vector<double> ts;
      std::vector<std::array<double, 2>> th;
      const runtime::BangBangJerkTrajectory bb(0.0, 1.57, 2.0);
      for (int k = 0; k <= 200; ++k) {
        ts.push_back(k * 0.01);
        th.push_back({bb.at(k * 0.01).theta_rad, bb.at(k * 0.01).theta_rad});
      }
      th.back() = {1.57, 1.57};
      traj = std::make_unique<arm::JointTrajectory>(std::move(ts), std::move(th));
      duration = 4.0;
      move_start = 0;
      hold_end = duration;
      target = 1.57;
      travel = 1.57;
      break;
    }
    case ControllerScenario::admittance:
      init.theta_rad = {0.0, 0.3};
      intent = {0.3, {{1.0, 2.0, 0.3, 1.3}, {5.0, 2.0, 1.3, 0.3}}};
      duration = 8.0;
      move_start = 1.0;
      hold_end = 5.0;
      target = 1.3;
      travel = 1.0;
      break;
    case ControllerScenario::load:
      init.theta_rad = {0.0, 0.3};
      intent = {0.3, {{0.5, 1.5, 0.3, 1.2}}};
      duration = 10.0;
      move_start = 0.5;
      hold_end = 10.0;
      target = 1.2;
      travel = 0.9;
      break;
  }

  std::unique_ptr<SimulatedWearer> wearer;
  if (upper) wearer = std::make_unique<SimulatedWearer>(o.wearer, o.seed);
  std::vector<double> t_true;
  std::array<std::vector<double>, 2> th_true;
  std::vector<double> tau_true, tau_load, intent_rad;
  SimArmLinkOptions so;
  so.period_s = kTick_s;
  so.paced = false;
  so.human_torque = [&](double t, const ArmState& s) {
    if (stop_requested()) arm::request_arm_stop();  // Ctrl-C: the loop ends within one tick
    t_true.push_back(t);
    th_true[0].push_back(s.theta_rad[0]);
    th_true[1].push_back(s.theta_rad[1]);
    const double lever = truth.links.link[1].length_m;
    tau_load.push_back(load * truth.links.gravity_m_s2 * lever *
                       std::sin(s.theta_rad[0] + s.theta_rad[1]));
    double tau = 0;
    if (wearer) {
      const runtime::ReferenceSample r = intent.at(t);
      intent_rad.push_back(r.theta_rad);
      tau = wearer->advance(t, s, r.theta_rad, r.dtheta_rad_s);
    }
    tau_true.push_back(tau);
    return tau;
  };
  ArmPlantOptions po;
  po.current_lag_s = o.current_lag_s;
  SimArmLink link(std::make_unique<ArmPlant>(truth, init, po), so);

  arm::ArmProgramOptions ao;
  ao.mode = upper ? arm::ArmMode::admittance : arm::ArmMode::trajectory;
  ao.trajectory = traj.get();
  ao.duration_s = duration;
  ao.undo_velocity_filter = o.undo_velocity_filter;
  ao.log_dir = o.log_dir;
  ao.gains.current_lead_s = o.current_lead_s;
  ao.silence_timeout_s = 1e9;  // unpaced: wall-clock silence means nothing here
  if (wearer)
    ao.emg_feed = [&](double, const std::function<void(const arm::EmgRow&)>& sink) {
      wearer->drain(sink);
    };
  arm::clear_arm_requests();
  res.run = arm::run_arm(link, arm::PackPaths{}, packs, ao);
  throw_if_stop_requested();

  // The run's own log: references, estimated torque and currents per tick.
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
    if (k >= t_true.size() || !r.enabled) continue;
    res.time_s.push_back(t_true[k]);
    for (int j = 0; j < 2; ++j) {
      res.theta_rad[j].push_back(th_true[j][k]);
      res.current_A[j].push_back(r.joint[j].current_cmd_A);
    }
    if (upper) {
      res.reference_rad[0].push_back(init.theta_rad[0]);
      res.reference_rad[1].push_back(intent_rad[k]);
    } else {
      res.reference_rad[0].push_back(r.joint[0].theta_ref_rad);
      res.reference_rad[1].push_back(r.joint[1].theta_ref_rad);
    }
    res.wearer_torque_Nm.push_back(tau_true[k]);
    res.estimated_torque_Nm.push_back(r.human_torque_Nm);
    res.load_torque_Nm.push_back(tau_load[k]);
  }
  if (res.time_s.empty()) throw std::runtime_error("the scenario ran no controller tick");

  if (upper) {
    res.joint[0] =
        figures(res.time_s, res.theta_rad[0], init.theta_rad[0], 1.0, move_start, hold_end);
    res.joint[0].overshoot_rad = NAN;  // a hold has no overshoot to speak of
    res.joint[1] = figures(res.time_s, res.theta_rad[1], target, travel, move_start, hold_end);
    std::vector<double> est, tru;
    for (std::size_t k = 0; k < res.time_s.size(); ++k)
      if (res.time_s[k] > 0.5) {
        est.push_back(res.estimated_torque_Nm[k]);
        tru.push_back(res.wearer_torque_Nm[k]);
      }
    res.estimator_nmse = models::nmse_fitness(tru, est);
  } else {
    for (int j = 0; j < 2; ++j)
      res.joint[j] = figures(res.time_s, res.theta_rad[j], target, travel, move_start, hold_end);
  }
  if (o.scenario == ControllerScenario::load) {
    double tw = 0, tl = 0;
    int n = 0;
    for (std::size_t k = 0; k < res.time_s.size(); ++k)
      if (res.time_s[k] >= hold_end - 4.0) {
        tw += res.wearer_torque_Nm[k];
        tl += res.load_torque_Nm[k];
        ++n;
      }
    if (n > 0 && tl > 0) res.load_share = 1.0 - tw / tl;
    res.notes.push_back(
        "load share = 1 - wearer torque / load torque, both averaged over the hold's last 4 s");
  }
  return res;
}

std::vector<std::pair<std::string, bool>> controller_checks(const ControllerScenarioResult& r) {
  std::vector<std::pair<std::string, bool>> c;
  const char* names[2] = {"shoulder", "elbow"};
  if (r.scenario == ControllerScenario::trajectory)
    for (int k = 0; k < 2; ++k) {
      const JointFigures& f = r.joint[k];
      // A figure that could not be computed (NaN) fails: nothing is passed unmeasured.
      c.emplace_back(std::string(names[k]) + "_no_overshoot",
                     f.overshoot_rad <= kNoOvershootTolerance_rad);
      c.emplace_back(std::string(names[k]) + "_zero_steady_state_error",
                     f.steady_state_error_rad <= kZeroSteadyStateErrorTolerance_rad);
    }
  if (r.scenario == ControllerScenario::load)
    c.emplace_back("load_share_at_least_50_percent",
                   r.load_share && *r.load_share >= kRequiredLoadShare);
  c.emplace_back("run_finished", r.run.reason == arm::StopReason::finished);
  return c;
}

bool controller_checks_pass(const ControllerScenarioResult& r) {
  for (const auto& [name, ok] : controller_checks(r))
    if (!ok) return false;
  return true;
}

nlohmann::json controller_report_json(const ControllerScenarioResult& r,
                                      const nlohmann::json& context) {
  nlohmann::json j = context;
  j["scenario"] = to_string(r.scenario);
  j["mismatch"] = r.mismatch;
  auto num = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  const char* names[2] = {"shoulder", "elbow"};
  for (int k = 0; k < 2; ++k) {
    const JointFigures& f = r.joint[k];
    j["joints"][names[k]] = {{"target_rad", f.target_rad},
                             {"overshoot_rad", num(f.overshoot_rad)},
                             {"settling_time_s", num(f.settling_time_s)},
                             {"steady_state_error_rad", num(f.steady_state_error_rad)}};
  }
  std::vector<std::string> failed;
  for (const auto& [name, ok] : controller_checks(r)) {
    j["checks"][name] = ok;
    if (!ok) failed.push_back(name);
  }
  j["verdict"] = failed.empty() ? "pass" : "fail";
  j["failed_checks"] = failed;
  j["checks_tolerance"] = {{"no_overshoot_rad", kNoOvershootTolerance_rad},
                           {"zero_steady_state_error_rad", kZeroSteadyStateErrorTolerance_rad},
                           {"load_share_required", kRequiredLoadShare}};
  if (r.load_share) j["load_share"] = *r.load_share;
  if (r.estimator_nmse) j["estimator_torque_nmse"] = *r.estimator_nmse;
  const auto& st = r.run.stats;
  j["run"] = {{"stopped", arm::to_string(r.run.reason)},
              {"ticks", st.ticks},
              {"max_abs_current_A", {st.max_abs_current_A[0], st.max_abs_current_A[1]}}};
  j["notes"] = r.notes;
  return j;
}

namespace {
std::string join_names(const nlohmann::json& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n.get<std::string>();
  return out;
}
}  // namespace

void write_controller_report(const std::string& dir, const ControllerScenarioResult& r,
                             const nlohmann::json& context) {
  if (!gnuplot_available())
    throw std::runtime_error("gnuplot not found: install gnuplot-nox (scripts/setup.sh does)");
  fs::create_directories(dir);
  check_folder_writable(dir);
  const fs::path work =
      fs::temp_directory_path() / ("axo-controller-report-" + std::to_string(::getpid()));
  fs::create_directories(work);
  const nlohmann::json j = controller_report_json(r, context);
  auto fmt = [](const nlohmann::json& v, int prec = 4) {
    if (!v.is_number()) return std::string("-");
    char b[48];
    std::snprintf(b, sizeof b, "%.*g", prec, v.get<double>());
    return std::string(b);
  };
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>axo-controller-sim "
       "report</title>\n<style>body{font-family:'DejaVu Sans',sans-serif;margin:2em;max-width:"
       "1100px}table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid "
       "#bbb;padding:.3em "
       ".6em;text-align:right}th{background:#eee}td.l,th.l{text-align:left}.pass{color:#0a0;"
       "font-weight:bold}.fail{color:#c00;font-weight:bold}figure{margin:1em 0}</style></head>"
       "<body>\n<h1>axo-controller-sim: "
    << to_string(r.scenario) << "</h1>\n<p>Plant dynamics x " << fmt(1.0 + r.mismatch)
    << " against the arm pack; the loop is axo-arm's own (" << j["run"]["ticks"].get<long>()
    << " ticks at 200 Hz, stopped: " << j["run"]["stopped"].get<std::string>()
    << ").</p>\n<p class=verdict>Verdict: <b class="
    << (j["verdict"] == "pass" ? "pass>PASS" : "fail>FAIL") << "</b>"
    << (j["failed_checks"].empty() ? std::string(": every check met")
                                   : ": not met: " + join_names(j["failed_checks"]))
    << ".</p>\n<table><tr><th class=l>joint</th><th>target [rad]</th><th>overshoot [rad]</th>"
       "<th>settling time (2 %) [s]</th><th>steady-state error [rad]</th><th>no overshoot "
       "(&le; "
    << fmt(kNoOvershootTolerance_rad, 3) << " rad)</th><th>zero steady-state error (&le; "
    << fmt(kZeroSteadyStateErrorTolerance_rad, 3) << " rad)</th></tr>\n";
  for (const char* n : {"shoulder", "elbow"}) {
    const auto& f = j["joints"][n];
    h << "<tr><td class=l>" << n << "</td><td>" << fmt(f["target_rad"]) << "</td><td>"
      << fmt(f["overshoot_rad"]) << "</td><td>" << fmt(f["settling_time_s"]) << "</td><td>"
      << fmt(f["steady_state_error_rad"]) << "</td>";
    for (const char* what : {"_no_overshoot", "_zero_steady_state_error"}) {
      const std::string check = std::string(n) + what;
      h << "<td>";
      if (j["checks"].contains(check))
        h << (j["checks"][check].get<bool>() ? "<span class=pass>PASS</span>"
                                             : "<span class=fail>FAIL</span>");
      else
        h << "-";
      h << "</td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n";
  if (r.load_share)
    h << "<p>Load share carried by the arm: <b>" << fmt(100 * *r.load_share, 3)
      << " %</b> (requirement 50 %, thesis 3.2.4): "
      << (*r.load_share >= kRequiredLoadShare ? "<span class=pass>PASS</span>"
                                              : "<span class=fail>FAIL</span>")
      << ".</p>\n";
  if (r.estimator_nmse)
    h << "<p>Estimated against true wearer torque: NMSE " << fmt(*r.estimator_nmse) << ".</p>\n";
  const bool upper = r.scenario != ControllerScenario::trajectory;
  std::vector<PlotPanel> panels{
      {"shoulder [rad]",
       {{"true angle", r.theta_rad[0], "#1f77b4", ""},
        {upper ? "hold" : "reference", r.reference_rad[0], "#d62728", "2"}}},
      {"elbow [rad]",
       {{"true angle", r.theta_rad[1], "#1f77b4", ""},
        {upper ? "wearer's intent" : "reference", r.reference_rad[1], "#d62728", "2"}}},
      {"current [A]",
       {{"shoulder", r.current_A[0], "#2ca02c", ""}, {"elbow", r.current_A[1], "#9467bd", ""}}}};
  if (upper) {
    PlotPanel p{"elbow torque [N m]",
                {{"wearer (true)", r.wearer_torque_Nm, "#1f77b4", ""},
                 {"estimated", r.estimated_torque_Nm, "#d62728", "2"}}};
    if (r.load_share) p.lines.push_back({"load", r.load_torque_Nm, "#7f7f7f", "3"});
    panels.push_back(p);
  }
  h << "<figure class=plot data-record=\"" << to_string(r.scenario) << "\">"
    << render_svg_plot(r.time_s, panels, work, "scenario")
    << "<figcaption>True joint angles against the reference (or the wearer's intent), the "
       "currents commanded"
    << (upper ? ", and the wearer's elbow torque with the on-arm estimate" : "")
    << ".</figcaption></figure>\n";
  for (const auto& n : r.notes) h << "<p class=note>" << n << "</p>\n";
  h << "</body></html>\n";
  write_file_atomically((fs::path(dir) / "report.json").string(), j.dump(2) + "\n");
  write_file_atomically((fs::path(dir) / "report.html").string(), h.str());
  fs::remove_all(work);
}

}  // namespace axo::ident
