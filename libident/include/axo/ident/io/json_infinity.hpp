// JSON has no infinity: nlohmann-json writes a non-finite double as null (the best objective of a
// generation with no feasible point, say). Checkpoints read null back as infinity, here.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

namespace axo::ident {

inline double number_or_infinity(const nlohmann::json& j) {
  return j.is_null() ? INFINITY : j.get<double>();
}

inline std::vector<double> numbers_or_infinity(const nlohmann::json& array) {
  std::vector<double> v;
  for (const auto& e : array) v.push_back(number_or_infinity(e));
  return v;
}

}  // namespace axo::ident
