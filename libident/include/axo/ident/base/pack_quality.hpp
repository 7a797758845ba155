// Whether a pack is fit to deploy, judged from what the fit itself recorded in it, by one rule
// for every kind (docs/reference/formats.md#packs, `quality`):
//
//  - its scores meet the thesis's requirement (requirements.hpp): on the validation records when
//    the fit had some, the pooled figure and every record (the rule axo-validate's verdict
//    follows); without validation records, the pooled fit figure;
//  - no parameter sits on a bound (the one exception: a current monitor's time constant at its
//    lower bound 0, which is the physical finding "no lag", not a limit the fit ran into);
//  - every parameter the data are said to determine has a standard error (joint-motor: the
//    identifiable ratios; arm: the refitted quantities), and no muscle parameter is flagged
//    poorly identifiable;
//  - an arm refit does not start from a joint pack marked poor.
//
// A pack that fails any of these is poor. The fitters write a poor pack only when asked
// (--accept-poor), with `quality.poor` true; the runtime refuses such a pack unless its own
// command line allows it (arm_runtime_config.hpp).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "axo/models/pack/pack_envelope.hpp"

namespace axo::ident {

struct PackQuality {
  bool poor{false};
  std::string judged_on;             ///< "validation" or "fit": which records the scores are from
  double pooled_nmse{};              ///< of those records
  double requirement{};              ///< the NMSE they must reach
  std::vector<std::string> reasons;  ///< why poor, one phrase each (empty when not)
};

/// The quality of a pack body (before it is sealed) of `kind`.
PackQuality assess_pack_quality(const nlohmann::json& body, models::PackKind kind);

/// As recorded in the pack's `quality`.
nlohmann::json to_json(const PackQuality& q);

/// `body` with its `quality` set: what every fitter seals.
nlohmann::json with_quality(nlohmann::json body, models::PackKind kind);

/// The line a fitter ends with: GOOD or POOR in capitals, the figure against the requirement,
/// the reasons, and what was done (`written`: the pack was written).
std::string quality_verdict_line(const PackQuality& q, bool written);

}  // namespace axo::ident
