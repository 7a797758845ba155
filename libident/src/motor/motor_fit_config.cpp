#include "axo/ident/motor/motor_fit_config.hpp"

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/json_schema_check.hpp"
#include "axo/ident/io/numeric_csv.hpp"

namespace axo::ident {

namespace {

const char* kSchema = R"({
  "type": "object",
  "required": ["format", "version", "velocity_zero_offset_rad_s", "velocity_zero", "current_monitor",
               "screening", "joints", "skip_first_rows",
               "steady_state", "dynamic", "one_stage", "arm"],
  "additionalProperties": false,
  "definitions": {
    "pos": {"type": "number", "exclusiveMinimum": 0},
    "triple3": {"type": "object", "required": ["beta", "gamma", "sigma"], "additionalProperties": false,
                "properties": {"beta": {"$ref": "#/definitions/pos"}, "gamma": {"$ref": "#/definitions/pos"},
                               "sigma": {"$ref": "#/definitions/pos"}}},
    "ktkf": {"type": "object", "required": ["k_t", "k_f"], "additionalProperties": false,
             "properties": {"k_t": {"$ref": "#/definitions/pos"}, "k_f": {"$ref": "#/definitions/pos"}}},
    "four": {"type": "object", "required": ["k_t", "viscous_motor_side", "coulomb_motor_side", "sigma"],
             "additionalProperties": false,
             "properties": {"k_t": {"$ref": "#/definitions/pos"}, "viscous_motor_side": {"$ref": "#/definitions/pos"},
                            "coulomb_motor_side": {"$ref": "#/definitions/pos"}, "sigma": {"$ref": "#/definitions/pos"}}},
    "pair": {"type": "array", "minItems": 2, "maxItems": 2, "items": {"$ref": "#/definitions/pos"}},
    "armb": {"type": "object", "required": ["coulomb_motor_side", "sigma"], "additionalProperties": false,
             "properties": {"coulomb_motor_side": {"$ref": "#/definitions/pair"}, "sigma": {"$ref": "#/definitions/pair"}}},
    "joint": {"type": "object", "required": ["inertia_motor_side", "gear_ratio"], "additionalProperties": false,
              "properties": {"inertia_motor_side": {"$ref": "#/definitions/pos"}, "gear_ratio": {"$ref": "#/definitions/pos"}}},
    "link": {"type": "object", "required": ["a", "m", "c", "I"], "additionalProperties": false,
             "properties": {"a": {"$ref": "#/definitions/pos"}, "m": {"$ref": "#/definitions/pos"},
                            "c": {"$ref": "#/definitions/pos"}, "I": {"$ref": "#/definitions/pos"}}}
  },
  "properties": {
    "format": {"enum": ["axo-fit-motor-config"]},
    "version": {"enum": [1]},
    "velocity_zero_offset_rad_s": {"type": "number", "minimum": -20, "maximum": 20},
    "velocity_zero": {"type": "object", "additionalProperties": false,
      "required": ["estimate", "min_angle_span_s", "warn_beyond_counts"],
      "properties": {"estimate": {"type": "boolean"}, "min_angle_span_s": {"$ref": "#/definitions/pos"},
                     "warn_beyond_counts": {"$ref": "#/definitions/pos"}}},
    "current_monitor": {"type": "object", "additionalProperties": false,
      "required": ["fit", "initial_s", "lower_s", "upper_s"],
      "properties": {"fit": {"type": "boolean"}, "initial_s": {"type": "number", "minimum": 0, "maximum": 1},
                     "lower_s": {"type": "number", "minimum": 0, "maximum": 1},
                     "upper_s": {"type": "number", "minimum": 0, "maximum": 1}}},
    "screening": {"type": "object", "additionalProperties": false,
      "required": ["enabled", "end_stops_deg", "end_stop_margin_deg", "angle_valid_deg", "stall",
                   "failed_run", "low_excitation", "clock_gap_s", "settle_s",
                   "validation_max_flagged_fraction"],
      "properties": {
        "enabled": {"type": "boolean"},
        "end_stops_deg": {"type": "object", "required": ["shoulder", "elbow"], "additionalProperties": false,
          "properties": {"shoulder": {"type": "array", "maxItems": 2, "items": {"type": "number"}},
                         "elbow": {"type": "array", "maxItems": 2, "items": {"type": "number"}}}},
        "end_stop_margin_deg": {"$ref": "#/definitions/pos"},
        "angle_valid_deg": {"type": "array", "minItems": 2, "maxItems": 2, "items": {"type": "number"}},
        "stall": {"type": "object", "additionalProperties": false,
          "required": ["min_duration_s", "velocity_counts", "min_current_A"],
          "properties": {"min_duration_s": {"$ref": "#/definitions/pos"}, "velocity_counts": {"$ref": "#/definitions/pos"},
                         "min_current_A": {"$ref": "#/definitions/pos"}}},
        "failed_run": {"type": "object", "additionalProperties": false,
          "required": ["current_A", "min_active_fraction"],
          "properties": {"current_A": {"$ref": "#/definitions/pos"},
                         "min_active_fraction": {"type": "number", "minimum": 0, "maximum": 1}}},
        "low_excitation": {"type": "object", "additionalProperties": false,
          "required": ["moving_speed_rad_s", "min_moving_fraction"],
          "properties": {"moving_speed_rad_s": {"$ref": "#/definitions/pos"},
                         "min_moving_fraction": {"type": "number", "minimum": 0, "maximum": 1}}},
        "clock_gap_s": {"$ref": "#/definitions/pos"},
        "settle_s": {"type": "number", "minimum": 0, "maximum": 10},
        "validation_max_flagged_fraction": {"type": "number", "minimum": 0, "maximum": 1}}},
    "joints": {"type": "object", "required": ["shoulder", "elbow"], "additionalProperties": false,
               "properties": {"shoulder": {"$ref": "#/definitions/joint"}, "elbow": {"$ref": "#/definitions/joint"}}},
    "skip_first_rows": {"type": "integer", "minimum": 0, "maximum": 1000},
    "steady_state": {"type": "object", "additionalProperties": false,
      "required": ["smoothing_points", "zero_acceleration_threshold_rad_s2", "window_points",
                   "undo_driver_filter", "initial", "lower", "upper"],
      "properties": {"smoothing_points": {"type": "integer", "minimum": 1, "maximum": 101},
                     "window_points": {"type": "integer", "minimum": 1, "maximum": 1001},
                     "undo_driver_filter": {"type": "boolean"},
                     "zero_acceleration_threshold_rad_s2": {"$ref": "#/definitions/pos"},
                     "initial": {"$ref": "#/definitions/triple3"}, "lower": {"$ref": "#/definitions/triple3"},
                     "upper": {"$ref": "#/definitions/triple3"}}},
    "dynamic": {"type": "object", "additionalProperties": false,
      "required": ["hold", "integrator", "substeps", "score_filtered", "initial", "lower", "upper"],
      "properties": {"hold": {"enum": ["zoh", "foh"]}, "integrator": {"enum": ["rk4", "euler"]},
                     "substeps": {"type": "integer", "minimum": 1, "maximum": 100},
                     "score_filtered": {"type": "boolean"},
                     "initial": {"$ref": "#/definitions/ktkf"}, "lower": {"$ref": "#/definitions/ktkf"},
                     "upper": {"$ref": "#/definitions/ktkf"}}},
    "one_stage": {"type": "object", "additionalProperties": false, "required": ["initial", "lower", "upper"],
      "properties": {"initial": {"$ref": "#/definitions/four"}, "lower": {"$ref": "#/definitions/four"},
                     "upper": {"$ref": "#/definitions/four"}}},
    "arm": {"type": "object", "additionalProperties": false,
      "required": ["links", "gravity", "refit", "link_mass_scale", "lower", "upper"],
      "properties": {"links": {"type": "array", "minItems": 2, "maxItems": 2, "items": {"$ref": "#/definitions/link"}},
                     "gravity": {"$ref": "#/definitions/pos"},
                     "refit": {"enum": ["map", "coulomb"]},
                     "link_mass_scale": {"type": "object", "additionalProperties": false,
                       "required": ["lower", "upper", "prior_log_sd"],
                       "properties": {"lower": {"$ref": "#/definitions/pos"}, "upper": {"$ref": "#/definitions/pos"},
                                      "prior_log_sd": {"$ref": "#/definitions/pos"}}},
                     "lower": {"$ref": "#/definitions/armb"}, "upper": {"$ref": "#/definitions/armb"}}}
  }
})";

Bounded3 bounded(const nlohmann::json& block, const char* key, const std::string& where,
                 const std::string& path) {
  Bounded3 b{block["initial"][key].get<double>(), block["lower"][key].get<double>(),
             block["upper"][key].get<double>()};
  if (!(b.lower < b.upper) || b.initial < b.lower || b.initial > b.upper)
    throw InputError(path, 0,
                     "field '" + where +
                         "': need lower < upper and the initial value between them "
                         "for '" +
                         key + "'");
  return b;
}

void read_screening(const nlohmann::json& j, const std::string& name, MotorFitConfig& c) {
  const auto& sc = j["screening"];
  ScreeningConfig& s = c.screening;
  s.enabled = sc["enabled"];
  for (int k = 0; k < 2; ++k)
    s.end_stops_deg[k] =
        sc["end_stops_deg"][k == 0 ? "shoulder" : "elbow"].get<std::vector<double>>();
  s.end_stop_margin_deg = sc["end_stop_margin_deg"];
  s.angle_valid_deg = {sc["angle_valid_deg"][0].get<double>(),
                       sc["angle_valid_deg"][1].get<double>()};
  if (!(s.angle_valid_deg[0] < s.angle_valid_deg[1]))
    throw InputError(name, 0,
                     "field 'screening.angle_valid_deg': need [lower, upper], lower < upper");
  s.stall_min_duration_s = sc["stall"]["min_duration_s"];
  s.stall_velocity_counts = sc["stall"]["velocity_counts"];
  s.stall_min_current_A = sc["stall"]["min_current_A"];
  s.failed_current_A = sc["failed_run"]["current_A"];
  s.failed_min_active_fraction = sc["failed_run"]["min_active_fraction"];
  s.moving_speed_rad_s = sc["low_excitation"]["moving_speed_rad_s"];
  s.min_moving_fraction = sc["low_excitation"]["min_moving_fraction"];
  s.clock_gap_s = sc["clock_gap_s"];
  s.settle_s = sc["settle_s"];
  s.validation_max_flagged_fraction = sc["validation_max_flagged_fraction"];
}

void read_steady_state(const nlohmann::json& j, const std::string& name, MotorFitConfig& c) {
  const auto& ss = j["steady_state"];
  c.smoothing_points = ss["smoothing_points"];
  if (c.smoothing_points % 2 == 0)
    throw InputError(name, 0,
                     "field 'steady_state.smoothing_points': must be odd (a centred average)");
  c.zero_acceleration_threshold_rad_s2 = ss["zero_acceleration_threshold_rad_s2"];
  c.steady_window_points = ss["window_points"];
  if (c.steady_window_points % 2 == 0)
    throw InputError(name, 0, "field 'steady_state.window_points': must be odd (a centred window)");
  c.steady_undo_driver_filter = ss["undo_driver_filter"];
  c.beta = bounded(ss, "beta", "steady_state", name);
  c.gamma = bounded(ss, "gamma", "steady_state", name);
  c.sigma = bounded(ss, "sigma", "steady_state", name);
}

void read_arm(const nlohmann::json& j, const std::string& name, MotorFitConfig& c) {
  const auto& arm = j["arm"];
  for (int k = 0; k < 2; ++k) {
    const auto& l = arm["links"][k];
    c.links.link[k] = {l["a"], l["m"], l["c"], l["I"]};
    c.arm_coulomb_lower[k] = arm["lower"]["coulomb_motor_side"][k];
    c.arm_coulomb_upper[k] = arm["upper"]["coulomb_motor_side"][k];
    c.arm_sigma_lower[k] = arm["lower"]["sigma"][k];
    c.arm_sigma_upper[k] = arm["upper"]["sigma"][k];
  }
  c.links.gravity_m_s2 = arm["gravity"];
  c.arm_refit_map = arm["refit"] == "map";
  c.arm_link_mass_scale_lower = arm["link_mass_scale"]["lower"];
  c.arm_link_mass_scale_upper = arm["link_mass_scale"]["upper"];
  c.arm_link_mass_scale_prior_log_sd = arm["link_mass_scale"]["prior_log_sd"];
  if (!(c.arm_link_mass_scale_lower < 1.0 && 1.0 < c.arm_link_mass_scale_upper))
    throw InputError(name, 0, "field 'arm.link_mass_scale': need lower < 1 < upper");
}

}  // namespace

MotorFitConfig load_motor_fit_config(const std::string& user_path) {
  nlohmann::json j = configuration_with_patch(default_motor_fit_config_text(), user_path);
  const std::string name = user_path.empty() ? "configs/fit-motor.json (built in)" : user_path;
  check_against_schema(name, j, kSchema);

  MotorFitConfig c;
  c.source = j;
  c.velocity_zero_offset_rad_s = j["velocity_zero_offset_rad_s"];
  c.inertia_motor_side = {j["joints"]["shoulder"]["inertia_motor_side"].get<double>(),
                          j["joints"]["elbow"]["inertia_motor_side"].get<double>()};
  c.gear_ratio = {j["joints"]["shoulder"]["gear_ratio"].get<double>(),
                  j["joints"]["elbow"]["gear_ratio"].get<double>()};
  c.skip_first_rows = j["skip_first_rows"];
  const auto& vz = j["velocity_zero"];
  c.estimate_velocity_zero = vz["estimate"];
  c.velocity_zero_min_angle_span_s = vz["min_angle_span_s"];
  c.velocity_zero_warn_counts = vz["warn_beyond_counts"];
  const auto& cm = j["current_monitor"];
  c.fit_current_monitor = cm["fit"];
  c.monitor_time_constant = {cm["initial_s"], cm["lower_s"], cm["upper_s"]};
  if (!(c.monitor_time_constant.lower < c.monitor_time_constant.upper) ||
      c.monitor_time_constant.initial < c.monitor_time_constant.lower ||
      c.monitor_time_constant.initial > c.monitor_time_constant.upper)
    throw InputError(name, 0,
                     "field 'current_monitor': need lower_s < upper_s and initial_s between them");
  read_screening(j, name, c);
  read_steady_state(j, name, c);
  const auto& dy = j["dynamic"];
  c.simulation.hold = parse_input_hold(dy["hold"]);
  c.simulation.integrator = dy["integrator"] == "rk4" ? FitIntegrator::rk4 : FitIntegrator::euler;
  c.simulation.substeps = dy["substeps"];
  c.simulation.driver_filter = dy["score_filtered"];
  c.k_t = bounded(dy, "k_t", "dynamic", name);
  c.k_f = bounded(dy, "k_f", "dynamic", name);
  const auto& os = j["one_stage"];
  c.os_k_t = bounded(os, "k_t", "one_stage", name);
  c.os_viscous = bounded(os, "viscous_motor_side", "one_stage", name);
  c.os_coulomb = bounded(os, "coulomb_motor_side", "one_stage", name);
  c.os_sigma = bounded(os, "sigma", "one_stage", name);
  read_arm(j, name, c);
  return c;
}

}  // namespace axo::ident
