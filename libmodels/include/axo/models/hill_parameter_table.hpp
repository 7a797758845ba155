// The one table of the Hill muscle's 13 parameters (thesis Table 10.1,
// `docs/reference/model.md#calibration-bounds-and-constraints`): name, unit, the authors' search
// bounds, a description, and where each lives in HillParameters.
//
// Everything that names, bounds or orders the parameters reads it: the calibration's default
// bounds and its configuration schema, the runtime's pack checks, the muscle-pack codec, the
// console and report tables, and the documentation's bounds table (checked by a test). A
// calibration vector holds 13 values per muscle in this order; `hill_index(m, p)` is the position
// of parameter p of muscle m, so code says `x[hill_index(m, HillParameter::L_CE0)]`, never
// `x[13 * m + 5]`.
#pragma once

#include <array>
#include <cstddef>

#include "axo/models/hill_muscle.hpp"

namespace axo::models {

/// The parameters in their order.
enum class HillParameter : std::size_t {
  C1,
  C2,
  A,
  d,
  L_max,
  L_CE0,
  L_ts,
  F_CEmax,
  xi,
  S_PE,
  S_SE,
  phi_m,
  phi_v
};
inline constexpr std::size_t kHillParameterCount = 13;

struct HillParameterInfo {
  HillParameter id;
  const char* name;  ///< in packs, configurations and reports
  const char* unit;  ///< "–" for a pure number
  double lower;      ///< the authors' search bounds: not physiology
  double upper;
  const char* description;
  double HillParameters::*member;
};

inline constexpr std::array<HillParameterInfo, kHillParameterCount> kHillParameterTable{{
    {HillParameter::C1, "C1", "–", -1, 1, "excitation filter: -C1 is a pole", &HillParameters::C1},
    {HillParameter::C2, "C2", "–", -1, 1, "excitation filter: -C2 is a pole", &HillParameters::C2},
    {HillParameter::A, "A", "–", 0.01, 1, "activation non-linearity", &HillParameters::A},
    {HillParameter::d, "d", "s", 0.01, 0.1, "electromechanical delay", &HillParameters::d_s},
    {HillParameter::L_max, "L_max_mm", "mm", 200, 900, "largest muscle-tendon length (PE range)",
     &HillParameters::L_max_mm},
    {HillParameter::L_CE0, "L_CE0_mm", "mm", 100, 400, "optimal contractile-element length",
     &HillParameters::L_CE0_mm},
    {HillParameter::L_ts, "L_ts_mm", "mm", 100, 400, "tendon slack length",
     &HillParameters::L_ts_mm},
    {HillParameter::F_CEmax, "F_CEmax", "N", 500, 10000, "maximal isometric force",
     &HillParameters::F_CEmax_N},
    {HillParameter::xi, "xi", "–", 0.5, 1, "fraction of fast fibres", &HillParameters::xi},
    {HillParameter::S_PE, "S_PE", "–", 1, 20, "parallel-element stiffness shape",
     &HillParameters::S_PE},
    {HillParameter::S_SE, "S_SE", "–", 1, 20, "tendon stiffness shape", &HillParameters::S_SE},
    {HillParameter::phi_m, "phi_m", "–", 0.1, 1, "force-length optimum, in L_CE0",
     &HillParameters::phi_m},
    {HillParameter::phi_v, "phi_v", "–", 0.1, 1, "force-length width, in L_CE0",
     &HillParameters::phi_v},
}};

constexpr const HillParameterInfo& hill_info(HillParameter p) {
  return kHillParameterTable[static_cast<std::size_t>(p)];
}

/// Position of parameter `p` of muscle `muscle` in a vector of 13 values per muscle.
constexpr std::size_t hill_index(std::size_t muscle, HillParameter p) {
  return kHillParameterCount * muscle + static_cast<std::size_t>(p);
}

/// Parameter `p` of a muscle's block of 13 values.
constexpr double hill_value(const double* block, HillParameter p) {
  return block[static_cast<std::size_t>(p)];
}

/// The 13 values of one muscle's block, in table order, as HillParameters (and back).
inline HillParameters hill_parameters_from(const double* block) {
  HillParameters h;
  for (std::size_t k = 0; k < kHillParameterCount; ++k) h.*kHillParameterTable[k].member = block[k];
  return h;
}
inline void write_hill_parameters(const HillParameters& h, double* block) {
  for (std::size_t k = 0; k < kHillParameterCount; ++k) block[k] = h.*kHillParameterTable[k].member;
}

/// One column of the table's bounds, `&HillParameterInfo::lower` or `&HillParameterInfo::upper`, in
/// table order.
inline std::array<double, kHillParameterCount> hill_bounds(double HillParameterInfo::*bound) {
  std::array<double, kHillParameterCount> v{};
  for (std::size_t k = 0; k < kHillParameterCount; ++k) v[k] = kHillParameterTable[k].*bound;
  return v;
}

}  // namespace axo::models
