// Packs read from files by the offline tools: the pack layer's envelope check
// (axo/models/pack/pack_envelope.hpp) and its codecs, with a FieldError turned into the tools'
// InputError ("<file>: field '<field>': <problem>") here and nowhere else.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "axo/ident/io/input_error.hpp"
#include "axo/models/pack/field_error.hpp"
#include "axo/models/pack/pack_envelope.hpp"

namespace axo::ident {

/// Runs `read` (which reads the pack of `path`), turning a FieldError, or a JSON type error a
/// reader did not foresee, into InputError naming the file.
template <class Read>
auto reading_pack_file(const std::string& path, Read&& read) {
  try {
    return std::forward<Read>(read)();
  } catch (const models::FieldError& e) {
    throw InputError(path, 0, e.message());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, std::string("malformed pack: ") + e.what());
  }
}

/// Reads a pack, refusing invalid JSON and a bad envelope (format, version, kind, a checksum
/// that does not match its content).
nlohmann::json read_pack_file(const std::string& path);

/// The kind of a pack read_pack_file accepted.
models::PackKind pack_kind(const nlohmann::json& pack);

}  // namespace axo::ident
