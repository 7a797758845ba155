// The time series behind a validation, for users' own plots (`axo-validate --series DIR`, and the
// Python API's records): per pack a folder, per record one CSV with the measured, modelled and
// residual (measured - modelled) series in the record's unit.
//
//   DIR/<pack file name without .json>/<record name>.csv
//   time_s,measured_<unit>,modelled_<unit>,residual_<unit>
//
// Numbers are the shortest decimals that read back as the same doubles. Names are made safe for a
// file system ('/', ':' and '@' become '_'); two packs with the same file name get -2, -3, ...
#pragma once

#include <string>
#include <vector>

#include "axo/ident/validate/pack_validation.hpp"

namespace axo::ident {

/// The CSV text of one record.
std::string series_csv(const ValidatedRecord& record);

/// Writes every record of every result under `folder` (created; each file atomically). Returns the
/// paths written, in order.
std::vector<std::string> write_validation_series(const std::string& folder,
                                                 const std::vector<PackValidation>& results);

}  // namespace axo::ident
