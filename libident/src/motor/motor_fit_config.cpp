#include "axo/ident/motor/motor_fit_config.hpp"

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/json_schema_check.hpp"
#include "axo/ident/io/numeric_csv.hpp"

namespace axo::ident {

namespace {

const char* kSchema = R"({
  "type": "object",
  "required": ["format", "version", "velocity_zero_offset_rad_s", "joints", "skip_first_rows",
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
    "arm": {"type": "object", "additionalProperties": false, "required": ["links", "gravity", "lower", "upper"],
      "properties": {"links": {"type": "array", "minItems": 2, "maxItems": 2, "items": {"$ref": "#/definitions/link"}},
                     "gravity": {"$ref": "#/definitions/pos"},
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
  return c;
}

}  // namespace axo::ident
