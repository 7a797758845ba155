// How a sampled input (the logged current) is continued between its samples.
//
// zero_order: held at the sample's value until the next sample (the thesis's simulation); it delays
//             a continuous current by about half a sample.
// first_order: linear between consecutive samples (the real current is continuous;
// `docs/reference/model.md#one-joint-motor-gear-and-friction`).
#pragma once

#include <stdexcept>
#include <string>

namespace axo::ident {

enum class InputHold { zero_order, first_order };

inline const char* to_string(InputHold h) { return h == InputHold::zero_order ? "zoh" : "foh"; }

inline InputHold parse_input_hold(const std::string& text) {
  if (text == "zoh") return InputHold::zero_order;
  if (text == "foh") return InputHold::first_order;
  throw std::invalid_argument("input hold '" + text + "': expected zoh or foh");
}

/// The input on [t0, t1] at time t: u0 (zero order) or the line from u0 to u1 (first order).
template <class U>
U hold_value(InputHold h, double t, double t0, double t1, const U& u0, const U& u1) {
  if (h == InputHold::zero_order) return u0;
  return u0 + (u1 - u0) * (t - t0) / (t1 - t0);
}

}  // namespace axo::ident
