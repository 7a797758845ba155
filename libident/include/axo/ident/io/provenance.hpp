// Where a result came from: the time, the exact command, and the SHA-256 of each input file, as
// every pack records them in its envelope; packs themselves are read by io/pack_file.hpp
// (`docs/reference/formats.md#packs`).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "axo/models/pack/pack_envelope.hpp"

namespace axo::ident {

/// UTC now as "YYYY-MM-DDThh:mm:ssZ"; SOURCE_DATE_EPOCH, when set, replaces now (reproducible
/// builds convention).
std::string iso_time_now();

/// The command line, arguments single-quoted where the shell would need it.
std::string command_line(int argc, const char* const* argv);

/// The command line without `option` and its value ("--threads 4" or "--threads=4"): for a
/// result that does not depend on that option, so that runs differing only there record the same.
std::string command_line_without(int argc, const char* const* argv, const std::string& option);

/// Lower-case hex SHA-256 of a file's bytes; throws InputError when it cannot be read.
std::string file_sha256(const std::string& path);

/// A file and its SHA-256, hashed now (when it is read, so that a record says what was used).
models::PackInput hashed_input(const std::string& path);
std::vector<models::PackInput> hashed_inputs(const std::vector<std::string>& paths);

/// [{"path": p, "sha256": h}, ...]
nlohmann::json to_json(const std::vector<models::PackInput>& inputs);

/// Who made a pack, when, from what: the envelope's provenance before the inputs are hashed.
struct Provenance {
  std::string tool;
  std::string command;
  std::string created;
  std::vector<models::PackInput> inputs;  ///< hashed_input() of each file read
};

/// The envelope of a pack of `kind` with this provenance.
models::PackEnvelope pack_envelope(const Provenance& provenance, models::PackKind kind);

}  // namespace axo::ident
