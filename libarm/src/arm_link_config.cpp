#include "axo/arm/arm_link_config.hpp"

#include <cmath>
#include <numbers>
#include <set>

namespace axo::arm {

extern const char* const kDefaultArmLinkJson;  // generated from configs/arm-link.json

namespace {

[[noreturn]] void fail(const std::string& source, const std::string& field,
                       const std::string& why) {
  throw LinkConfigError(source + ": field '" + field + "': " + why);
}

void only_keys(const nlohmann::json& j, const std::string& source, const std::string& where,
               const std::set<std::string>& keys) {
  if (!j.is_object()) fail(source, where.empty() ? "(top level)" : where, "expected an object");
  for (const auto& [k, v] : j.items())
    if (!keys.count(k))
      fail(source, where.empty() ? k : where + "." + k, "unknown field (a typo?)");
  for (const auto& k : keys)
    if (!j.contains(k)) fail(source, where.empty() ? k : where + "." + k, "missing");
}

double number(const nlohmann::json& j, const std::string& source, const std::string& field,
              double lo, double hi) {
  if (!j.is_number()) fail(source, field, "expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v) || v < lo || v > hi)
    fail(
        source, field,
        std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

int integer(const nlohmann::json& j, const std::string& source, const std::string& field,
            std::initializer_list<int> allowed) {
  if (!j.is_number_integer()) fail(source, field, "expected an integer");
  const long v = j.get<long>();
  for (int a : allowed)
    if (v == a) return a;
  std::string list;
  for (int a : allowed) list += (list.empty() ? "" : ", ") + std::to_string(a);
  fail(source, field, std::to_string(v) + " is not one of " + list);
}

int integer_in(const nlohmann::json& j, const std::string& source, const std::string& field, int lo,
               int hi) {
  if (!j.is_number_integer()) fail(source, field, "expected an integer");
  const long v = j.get<long>();
  if (v < lo || v > hi)
    fail(
        source, field,
        std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(v);
}

}  // namespace

const nlohmann::json& default_arm_link_json() {
  static const nlohmann::json j = nlohmann::json::parse(kDefaultArmLinkJson);
  return j;
}

ArmLinkConfig arm_link_config_from_json(const nlohmann::json& j, const std::string& source) {
  only_keys(j, source, "",
            {"format", "version", "firmware", "pwm_zero", "pwm_full_scale", "pwm_max", "joints",
             "trajectory_limits"});
  if (!j["format"].is_string() || j["format"] != "axo-arm-link")
    fail(source, "format", "expected \"axo-arm-link\"");
  if (!j["version"].is_number_integer() || j["version"] != 2)
    fail(source, "version",
         j["version"] == 1 ? "version 1 predates the board's enable fields: write version 2 with "
                             "\"firmware\": \"late-2016\" (or \"early-2016\" for a board "
                             "that takes 8 digits)"
                           : "only version 2 is known");
  ArmLinkConfig c;
  const auto fw = j["firmware"].is_string() ? parse_escon_firmware(j["firmware"].get<std::string>())
                                            : std::nullopt;
  if (!fw)
    fail(source, "firmware",
         "expected \"late-2016\" ($ + 10 digits with the enable fields, 115200 baud) or "
         "\"early-2016\" ($ + 8 digits, 9600 baud)");
  c.firmware = *fw;
  c.pwm_zero = integer_in(j["pwm_zero"], source, "pwm_zero", 0, 254);
  c.pwm_full_scale = integer_in(j["pwm_full_scale"], source, "pwm_full_scale", 1, 255);
  c.pwm_max = integer_in(j["pwm_max"], source, "pwm_max", c.pwm_zero + 1, 255);
  only_keys(j["joints"], source, "joints", {"shoulder", "elbow"});
  const char* names[2] = {"shoulder", "elbow"};
  for (int k = 0; k < 2; ++k) {
    const std::string w = std::string("joints.") + names[k];
    const nlohmann::json& J = j["joints"][names[k]];
    only_keys(J, source, w,
              {"channel", "current_gain_A", "command_offset_A", "positive_dir", "angle_offset_deg",
               "angle_sign", "velocity_sign", "velocity_offset_rad_s", "current_sign"});
    JointWiring& o = c.joint[k];
    o.channel = integer(J["channel"], source, w + ".channel", {1, 2});
    o.current_gain_A = number(J["current_gain_A"], source, w + ".current_gain_A", 1e-3, 50.0);
    o.command_offset_A = number(J["command_offset_A"], source, w + ".command_offset_A", -1.0, 1.0);
    o.positive_dir = integer(J["positive_dir"], source, w + ".positive_dir", {0, 1});
    o.angle_offset_deg = number(J["angle_offset_deg"], source, w + ".angle_offset_deg", -360, 360);
    o.angle_sign = integer(J["angle_sign"], source, w + ".angle_sign", {-1, 1});
    o.velocity_sign = integer(J["velocity_sign"], source, w + ".velocity_sign", {-1, 1});
    o.velocity_offset_rad_s =
        number(J["velocity_offset_rad_s"], source, w + ".velocity_offset_rad_s", -50.0, 50.0);
    o.current_sign = integer(J["current_sign"], source, w + ".current_sign", {-1, 1});
  }
  const nlohmann::json& T = j["trajectory_limits"];
  only_keys(T, source, "trajectory_limits",
            {"range_margin_deg", "max_speed_rad_s", "max_acceleration_rad_s2"});
  c.trajectory.range_margin_rad =
      number(T["range_margin_deg"], source, "trajectory_limits.range_margin_deg", 0.0, 30.0) *
      std::numbers::pi / 180.0;
  for (const char* f : {"max_speed_rad_s", "max_acceleration_rad_s2"}) {
    const std::string w = std::string("trajectory_limits.") + f;
    only_keys(T[f], source, w, {"shoulder", "elbow"});
    for (int k = 0; k < 2; ++k) {
      // Bounded above by what the loop's own fault allows (20 rad/s) and a person tolerates.
      const double v = number(T[f][names[k]], source, w + "." + names[k], 1e-3,
                              std::string(f) == "max_speed_rad_s" ? 20.0 : 200.0);
      (std::string(f) == "max_speed_rad_s" ? c.trajectory.max_speed_rad_s
                                           : c.trajectory.max_acceleration_rad_s2)[k] = v;
    }
  }
  if (c.joint[0].channel == c.joint[1].channel)
    fail(source, "joints.elbow.channel",
         "the shoulder already uses channel " + std::to_string(c.joint[0].channel));
  return c;
}

ArmLinkConfig arm_link_config_with_patch(const nlohmann::json& patch, const std::string& source) {
  nlohmann::json merged = default_arm_link_json();
  merged.merge_patch(patch);
  return arm_link_config_from_json(merged, source);
}

JointReading convert_counts(const JointWiring& w, const EsconChannelCounts& c, double N) {
  JointReading r;
  r.theta_rad =
      w.angle_sign * (escon_angle_deg(c.angle) - w.angle_offset_deg) * std::numbers::pi / 180.0;
  r.dtheta_rad_s =
      w.velocity_sign * (escon_velocity_rad_s(c.velocity) - w.velocity_offset_rad_s) / N;
  r.current_A = w.current_sign * escon_current_A(c.current);
  return r;
}

EsconChannelCounts encode_counts(const JointWiring& w, long time_ms, double theta_rad,
                                 double motor_velocity_rad_s, double current_A) {
  EsconChannelCounts c;
  c.channel = w.channel;
  c.time_ms = time_ms;
  c.angle =
      escon_angle_counts(theta_rad * 180.0 / std::numbers::pi / w.angle_sign + w.angle_offset_deg);
  c.velocity =
      escon_velocity_counts(motor_velocity_rad_s / w.velocity_sign + w.velocity_offset_rad_s);
  c.current = escon_current_counts(current_A / w.current_sign);
  return c;
}

EsconCommand encode_currents(const ArmLinkConfig& cfg, const std::array<double, 2>& current_A,
                             const std::array<bool, 2>& enable) {
  EsconCommand cmd = kEsconDisable;
  for (int j = 0; j < 2; ++j) {
    if (!enable[j]) continue;  // driver disabled: on 0, PWM 0
    const JointWiring& w = cfg.joint[j];
    const int ch = w.channel - 1;
    cmd.on[ch] = 1;
    const double i = current_A[j] + (current_A[j] != 0.0 ? w.command_offset_A : 0.0);
    if (!std::isfinite(i)) continue;  // enabled at zero current
    // Whole PWM steps, rounded toward zero: the current on the wire never exceeds the one asked
    // for (a step is G / pwm_full_scale, 15 mA for a 3 A driver). The 1e-9 keeps a current that
    // is a whole number of steps from losing one to the division's rounding.
    const double steps = std::floor(std::abs(i) / w.current_gain_A * cfg.pwm_full_scale + 1e-9);
    if (steps < 1.0) continue;
    const int pwm = std::min(cfg.pwm_max, cfg.pwm_zero + static_cast<int>(steps));
    cmd.pwm[ch] = pwm;
    cmd.dir[ch] = i >= 0 ? w.positive_dir : 1 - w.positive_dir;
  }
  return cmd;
}

std::array<double, 2> decode_currents(const ArmLinkConfig& cfg, const EsconCommand& c) {
  std::array<double, 2> i{};
  for (int j = 0; j < 2; ++j) {
    const JointWiring& w = cfg.joint[j];
    const int ch = w.channel - 1;
    if (c.on[ch] == 0) continue;  // the driver is disabled
    const int pwm = std::min(c.pwm[ch], cfg.pwm_max);
    if (pwm < cfg.pwm_zero) continue;
    const double mag = w.current_gain_A * (pwm - cfg.pwm_zero) / cfg.pwm_full_scale;
    i[j] = (c.dir[ch] == w.positive_dir ? mag : -mag);
  }
  return i;
}

}  // namespace axo::arm
