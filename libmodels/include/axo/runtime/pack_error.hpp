// The runtime's one refusal of a pack: "<source>: field '<field>': <problem>". Every loader reads
// packs through the pack layer (axo/models/pack/), whose FieldError is turned into a PackError
// here and nowhere else.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>

#include "axo/models/pack/field_error.hpp"

namespace axo::runtime {

class PackError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  PackError(const std::string& source, const models::FieldError& e)
      : std::runtime_error(source + ": " + e.message()) {}
};

/// Runs `read` (which reads a pack from `source`), turning the pack layer's FieldError, and any
/// JSON type error a reader did not foresee, into PackError.
template <class Read>
auto reading_pack(const std::string& source, Read&& read) {
  try {
    return std::forward<Read>(read)();
  } catch (const models::FieldError& e) {
    throw PackError(source, e);
  } catch (const nlohmann::json::exception& e) {
    throw PackError(source + ": malformed pack: " + e.what());
  }
}

}  // namespace axo::runtime
