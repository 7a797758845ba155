#include "axo/models/pack/muscle_parameters.hpp"

#include <cmath>

#include "axo/models/emg_chain.hpp"
#include "axo/models/hill_parameter_table.hpp"
#include "json_fields.hpp"

namespace axo::models {

const char* to_string(MuscleGeometry g) {
  return g == MuscleGeometry::excursion ? "excursion" : "pigeon-table";
}

nlohmann::json to_json(const MuscleChannel& m) {
  nlohmann::json j = {{"name", to_string(m.spec.muscle)},
                      {"channel", {{"band", m.band}, {"pod", m.pod}}}};
  for (const HillParameterInfo& f : kHillParameterTable) j[f.name] = m.spec.hill.*f.member;
  return j;
}

nlohmann::json to_json(const MuscleSetParameters& p) {
  nlohmann::json muscles = nlohmann::json::array();
  for (const MuscleChannel& m : p.muscles) muscles.push_back(to_json(m));
  return {{"model", p.model},
          {"emg_mode", p.emg_mode},
          {"emg_rate_hz", p.emg_rate_Hz},
          {"geometry", to_string(p.geometry)},
          // A whole rate is written as an integer (100, not 100.0), as packs always had it.
          {"torque_rate_hz", p.torque_rate_Hz == std::floor(p.torque_rate_Hz)
                                 ? nlohmann::json(static_cast<long long>(p.torque_rate_Hz))
                                 : nlohmann::json(p.torque_rate_Hz)},
          {"muscles", muscles}};
}

namespace {

using detail::number;
using detail::text;

MuscleChannel channel_from_json(const nlohmann::json& m, const std::string& w) {
  if (!m.is_object()) throw FieldError(w, "expected an object");
  MuscleChannel ch;
  const std::string name = text(m, "name", w + ".name");
  try {
    ch.spec.muscle = parse_muscle(name);
  } catch (const std::invalid_argument& e) {
    throw FieldError(w + ".name", e.what());
  }
  const nlohmann::json& c = detail::member(m, "channel", w + ".channel");
  ch.band = static_cast<int>(number(c, "band", w + ".channel.band"));
  ch.pod = static_cast<int>(number(c, "pod", w + ".channel.pod"));
  if (ch.band < 0 || ch.band > 1) throw FieldError(w + ".channel.band", "must be 0 or 1");
  if (ch.pod < 1 || ch.pod > 8) throw FieldError(w + ".channel.pod", "must be 1..8");
  for (const HillParameterInfo& f : kHillParameterTable) {
    const std::string field = w + "." + f.name;
    const double v = number(m, f.name, field);
    if (v < f.lower || v > f.upper)
      throw FieldError(
          field, std::to_string(v) + " is outside the bounds [" + std::to_string(f.lower) + ", " +
                     std::to_string(f.upper) +
                     "] of docs/reference/model.md#calibration-bounds-and-constraints");
    ch.spec.hill.*f.member = v;
  }
  const HillParameters& h = ch.spec.hill;
  if (!(h.L_max_mm > h.L_CE0_mm + h.L_ts_mm))
    throw FieldError(w + ".L_max_mm", "must exceed L_CE0_mm + L_ts_mm");
  if (!excitation_poles_admissible(h.C1, h.C2))
    throw FieldError(w + ".C1",
                     "C1, C2 outside the admissible set of thesis 9.2.1 (both negative, or "
                     "opposite signs with |C1| > |C2|)");
  return ch;
}

}  // namespace

MuscleSetParameters muscle_set_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw FieldError(where, "missing");
  MuscleSetParameters p;
  p.model = j.contains("model") && j["model"].is_string() ? j["model"].get<std::string>() : "";
  p.emg_mode = text(j, "emg_mode", where + ".emg_mode");
  if (p.emg_mode != "causal" && p.emg_mode != "thesis")
    throw FieldError(where + ".emg_mode", "'" + p.emg_mode + "': expected causal or thesis");
  p.emg_rate_Hz = number(j, "emg_rate_hz", where + ".emg_rate_hz");
  p.torque_rate_Hz = number(j, "torque_rate_hz", where + ".torque_rate_hz");
  const std::string geometry = text(j, "geometry", where + ".geometry");
  try {
    p.geometry = parse_muscle_geometry(geometry);
  } catch (const std::invalid_argument& e) {
    throw FieldError(where + ".geometry", e.what());
  }
  const auto ms = j.find("muscles");
  if (ms == j.end() || !ms->is_array() || ms->empty() || ms->size() > kMaxMuscles)
    throw FieldError(where + ".muscles", "expected a list of 1 to 4 muscles");
  for (std::size_t k = 0; k < ms->size(); ++k)
    p.muscles.push_back(channel_from_json((*ms)[k], where + ".muscles[" + std::to_string(k) + "]"));
  return p;
}

}  // namespace axo::models
