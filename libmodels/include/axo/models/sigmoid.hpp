// The smooth sign function of the friction model (thesis eq. 6.4,
// `docs/reference/model.md#one-joint-motor-gear-and-friction`).
//
//   sgm(w, sigma) = 2 / (1 + exp(-sigma w)) - 1 = tanh(sigma w / 2)
//
// The tanh form is used: it is exact, odd by construction and cannot overflow for large |w|.
// Templated on the scalar so that Ceres' Jet types flow through.
#pragma once

#include <cmath>

namespace axo::models {

template <class T>
T sgm(const T& omega, const T& sigma) {
  using std::tanh;
  return tanh(sigma * omega / T(2));
}

}  // namespace axo::models
