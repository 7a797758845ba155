// Reading one field of a pack's JSON for the codecs (private to libmodels): present, of its type,
// finite, or a FieldError naming its path.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "axo/models/pack/field_error.hpp"

namespace axo::models::detail {

/// j[key], which must exist; `field` is its path ("parameters.joints.elbow.k_t").
inline const nlohmann::json& member(const nlohmann::json& j, const char* key,
                                    const std::string& field) {
  if (!j.is_object()) throw FieldError(field.substr(0, field.rfind('.')), "expected an object");
  const auto it = j.find(key);
  if (it == j.end()) throw FieldError(field, "missing");
  return *it;
}

inline double number(const nlohmann::json& j, const char* key, const std::string& field) {
  const nlohmann::json& v = member(j, key, field);
  if (!v.is_number()) throw FieldError(field, "expected a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw FieldError(field, "not finite");
  return x;
}

inline std::string text(const nlohmann::json& j, const char* key, const std::string& field) {
  const nlohmann::json& v = member(j, key, field);
  if (!v.is_string()) throw FieldError(field, "expected a string");
  return v.get<std::string>();
}

}  // namespace axo::models::detail
