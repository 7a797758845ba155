// A pack's verdict in words and figures, and, for a failing one, why and what to try: the records
// that fail and the causes the pack and its scores show, each with what a lab can do about it. The
// console of axo-validate, report.html's banner and report.json's "explanation" say the same.
//
// The causes it can see (docs/guides/read-a-validation-report.md#when-a-verdict-fails):
//  - a fit record already below the requirement (the pack's own "fit" scores): the model cannot
//    make that signal, so held-out records cannot do better;
//  - parameters on a bound (the pack's "at_bound"): limits, not estimates;
//  - parameters the data do not place (the pack's "poorly_identifiable");
//  - a muscle model without the elbow's other flexors (two muscles) failing a record;
//  - a Kin-Com start found with a small margin over the next candidate.
#pragma once

#include <string>
#include <vector>

#include "axo/ident/validate/pack_validation.hpp"

namespace axo::ident {

/// An alignment margin below this is called small: five times the alignment's refusal threshold
/// (AlignmentOptions::min_margin, 0.01).
inline constexpr double kSmallAlignmentMargin = 0.05;

/// An NMSE fitness with the digits it needs: four decimals, more near 1 so that 1 - E keeps two
/// significant digits (0.99995, never "1" or "1.0000"); at most nine.
std::string fitness_text(double nmse);

/// A margin over a requirement, signed, with the decimals of its NMSE's fitness_text.
std::string margin_text(double nmse, double margin);

/// "PASS", "FAIL", or "FAIL (pooled passes, K of N records fail)": one verdict everywhere.
std::string verdict_words(const PackValidation& p);

/// One cause: what the pack or its scores show, and what to try.
struct VerdictCause {
  std::string seen;
  std::string to_try;
};

struct VerdictExplanation {
  bool passes{true};
  std::vector<std::string> failing_records;  ///< "name (NMSE 0.2322)"
  std::vector<VerdictCause> causes;          ///< empty when it passes
};

/// Why the pack's verdict fails (nothing for a passing pack).
VerdictExplanation explain_verdict(const PackValidation& p);

}  // namespace axo::ident
