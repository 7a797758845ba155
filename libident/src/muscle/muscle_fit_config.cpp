#include "axo/ident/muscle/muscle_fit_config.hpp"

#include <algorithm>
#include <functional>
#include <stdexcept>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/json_schema_check.hpp"

namespace axo::ident {

namespace {

/// The configuration's JSON Schema: its keys, and `lower` / `upper` by the Hill table's names, so
/// a misspelt key or parameter is refused instead of ignored (the channel map and the bounds'
/// relations are checked below, naming the field).
/// One model's search settings: every key required, none other allowed.
nlohmann::json search_schema() {
  const nlohmann::json integer = {{"type", "integer"}};
  const nlohmann::json number = {{"type", "number"}};
  const nlohmann::json boolean = {{"type", "boolean"}};
  auto object = [](const nlohmann::json& properties) {
    nlohmann::json required = nlohmann::json::array();
    for (const auto& [k, v] : properties.items()) required.push_back(k);
    return nlohmann::json{{"type", "object"},
                          {"additionalProperties", false},
                          {"required", required},
                          {"properties", properties}};
  };
  return object({{"cmaes", object({{"population", integer},
                                   {"initial_step", number},
                                   {"diagonal", boolean},
                                   {"early_projection", boolean},
                                   {"max_evaluations", integer},
                                   {"run_evaluations", integer},
                                   {"early_fit_samples", integer},
                                   {"early_min_record_samples", integer}})},
                 {"pso", object({{"generations", integer}})},
                 {"polish", object({{"iterations", integer},
                                    {"screen_iterations", integer},
                                    {"recombination", boolean}})}});
}

std::string muscle_fit_config_schema() {
  nlohmann::json bounds = {{"type", "object"},
                           {"additionalProperties", false},
                           {"properties", nlohmann::json::object()}};
  for (const models::HillParameterInfo& f : models::kHillParameterTable)
    bounds["properties"][f.name] = {{"type", "number"}};
  const nlohmann::json number = {{"type", "number"}};
  const nlohmann::json schema = {
      {"type", "object"},
      {"required", {"format", "version", "models", "geometry", "alignment", "search"}},
      {"additionalProperties", false},
      {"properties",
       {{"format", {{"enum", {"axo-fit-muscle-config"}}}},
        {"version", {{"enum", {1}}}},
        {"models", {{"type", "object"}}},
        {"geometry", {{"type", "string"}}},
        {"search", {{"type", "object"}, {"additionalProperties", search_schema()}}},
        {"lower", bounds},
        {"upper", bounds},
        {"alignment",
         {{"type", "object"},
          {"additionalProperties", false},
          {"properties",
           {{"min_peak", number}, {"min_margin", number}, {"exclusion_s", number}}}}}}}};
  return schema.dump();
}

}  // namespace

namespace {

using FieldRefusal = std::function<void(const std::string& field, const std::string& why)>;

void read_muscles(const nlohmann::json& j, const std::string& model, const FieldRefusal& bad,
                  MuscleModelSetup& setup) {
  if (!j.contains("models") || !j["models"].contains(model) || !j["models"][model].is_array() ||
      j["models"][model].empty() || j["models"][model].size() > models::kMaxMuscles)
    bad("models." + model, "expected a list of 1 to 4 muscles");
  for (std::size_t k = 0; k < j["models"][model].size(); ++k) {
    const auto& m = j["models"][model][k];
    const std::string w = "models." + model + "[" + std::to_string(k) + "]";
    try {
      setup.muscles.push_back(models::parse_muscle(m.value("name", "")));
    } catch (const std::invalid_argument& e) {
      bad(w + ".name", e.what());
    }
    const int band = m.value("band", -1), pod = m.value("pod", -1);
    if (band < 0 || band > 1) bad(w + ".band", "must be 0 or 1");
    if (pod < 1 || pod > 8) bad(w + ".pod", "must be 1..8");
    setup.channel.emplace_back(band, pod);
  }
  try {
    setup.geometry = models::parse_muscle_geometry(j.value("geometry", ""));
  } catch (const std::invalid_argument& e) {
    bad("geometry", e.what());
  }
}

/// The bounds default to the table of hill_parameter_table.hpp; `lower` and `upper` may override
/// any of them by name.
void read_bounds(const nlohmann::json& j, const FieldRefusal& bad, MuscleModelSetup& setup) {
  for (const char* side : {"lower", "upper"}) {
    if (!j.contains(side)) continue;
    if (!j[side].is_object()) bad(side, "expected an object of parameter names");
    for (const auto& item : j[side].items()) {
      const std::string name = item.key();
      const nlohmann::json& value = item.value();
      const auto* f =
          std::find_if(models::kHillParameterTable.begin(), models::kHillParameterTable.end(),
                       [&](const models::HillParameterInfo& i) { return name == i.name; });
      if (f == models::kHillParameterTable.end())
        bad(std::string(side) + "." + name, "not a Hill parameter");
      if (!value.is_number()) bad(std::string(side) + "." + name, "expected a number");
      const auto k = static_cast<std::size_t>(f->id);
      (side[0] == 'l' ? setup.lower : setup.upper)[k] = value.get<double>();
    }
  }
  for (const models::HillParameterInfo& f : models::kHillParameterTable) {
    const auto k = static_cast<std::size_t>(f.id);
    if (!(setup.lower[k] < setup.upper[k]))
      bad(std::string("lower.") + f.name, "must be below upper");
  }
}

/// `search.<model>`: the default search's settings, every one required (the schema says which),
/// each count positive.
OptimizerSettings read_search(const nlohmann::json& j, const std::string& model,
                              const FieldRefusal& bad) {
  const std::string at = "search." + model;
  if (!j.contains("search") || !j["search"].contains(model)) bad(at, "missing");
  const nlohmann::json& m = j["search"][model];
  auto positive = [&](const std::string& field, long v) {
    if (v <= 0) bad(at + "." + field, "must be positive");
    return v;
  };
  OptimizerSettings s;
  const nlohmann::json& c = m["cmaes"];
  s.cmaes.population = static_cast<int>(positive("cmaes.population", c["population"].get<long>()));
  s.cmaes.initial_step = c["initial_step"].get<double>();
  if (!(s.cmaes.initial_step > 0 && s.cmaes.initial_step <= 1))
    bad(at + ".cmaes.initial_step", "must be in (0, 1] (normalised coordinates)");
  s.cmaes.diagonal = c["diagonal"].get<bool>();
  s.cmaes.early_projection = c["early_projection"].get<bool>();
  s.cmaes.max_evaluations = positive("cmaes.max_evaluations", c["max_evaluations"].get<long>());
  s.cmaes.run_evaluations = positive("cmaes.run_evaluations", c["run_evaluations"].get<long>());
  s.cmaes.early_fit_samples = static_cast<std::size_t>(
      positive("cmaes.early_fit_samples", c["early_fit_samples"].get<long>()));
  s.cmaes.early_min_record_samples = static_cast<std::size_t>(
      positive("cmaes.early_min_record_samples", c["early_min_record_samples"].get<long>()));
  s.pso.generations =
      static_cast<int>(positive("pso.generations", m["pso"]["generations"].get<long>()));
  const nlohmann::json& p = m["polish"];
  s.polish_iterations =
      static_cast<int>(positive("polish.iterations", p["iterations"].get<long>()));
  s.polish_screen_iterations = p["screen_iterations"].get<int>();
  if (s.polish_screen_iterations < 0) bad(at + ".polish.screen_iterations", "must be 0 or more");
  s.polish_recombination = p["recombination"].get<bool>();
  return s;
}

}  // namespace

MuscleFitConfig load_muscle_fit_config(const std::string& model, const std::string& user_path) {
  nlohmann::json j = configuration_with_patch(default_muscle_fit_config_text(), user_path);
  const std::string name = user_path.empty() ? "configs/fit-muscle.json (built in)" : user_path;
  static const std::string schema = muscle_fit_config_schema();
  check_against_schema(name, j, schema);
  const FieldRefusal bad = [&](const std::string& field, const std::string& why) {
    throw InputError(name, 0, "field '" + field + "': " + why);
  };
  MuscleFitConfig c;
  c.source = j;
  c.setup.model = model;
  read_muscles(j, model, bad, c.setup);
  read_bounds(j, bad, c.setup);
  c.search = read_search(j, model, bad);
  const auto& al = j.value("alignment", nlohmann::json::object());
  c.alignment.min_peak = al.value("min_peak", c.alignment.min_peak);
  c.alignment.min_margin = al.value("min_margin", c.alignment.min_margin);
  c.alignment.exclusion_s = al.value("exclusion_s", c.alignment.exclusion_s);
  return c;
}

void check_muscle_model(const std::string& model) {
  if (model != "2-muscle" && model != "4-muscle")
    throw std::invalid_argument("model '" + model + "': expected 2-muscle or 4-muscle");
}

MuscleModelSetup thesis_muscle_model(const std::string& model) {
  check_muscle_model(model);
  return load_muscle_fit_config(model).setup;
}

}  // namespace axo::ident
