// axo-pack: sign packs so that a runtime configured with a trusted key loads only those.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "axo/cli/cli_conventions.hpp"
#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/json_schema_check.hpp"
#include "axo/ident/io/numeric_csv.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/models/pack/pack_checksum.hpp"
#include "axo/models/pack/pack_signature.hpp"

using namespace axo;
namespace fs = std::filesystem;

namespace {
nlohmann::json read_json(const std::string& path) {
  return ident::parse_json_text(path, ident::read_text_file(path));
}

struct Options {
  std::string key_out, key_path, pack_path, out_path;
  bool json = false;
};

int keygen(const Options& o) {
  const std::string& key_out = o.key_out;
  const std::string pub = key_out + ".pub";
  if (fs::exists(key_out) || fs::exists(pub))
    throw std::runtime_error(key_out + ": exists; refusing to overwrite a key");
  const fs::path parent = fs::path(key_out).parent_path();
  ident::check_folder_writable(parent.empty() ? "." : parent.string());
  const models::KeyPair k = models::generate_key_pair();
  // The secret key is readable by its owner only.
  ident::write_file_atomically(key_out, models::secret_key_json(k).dump(2) + "\n", 0600);
  ident::write_file_atomically(pub, models::public_key_json(k.public_key).dump(2) + "\n");
  std::cout << "wrote " << key_out << " (secret) and " << pub << " (public "
            << models::to_hex(k.public_key.data(), 8) << "...)\n";
  return 0;
}

int sign(const Options& o, const nlohmann::json& pack) {
  const std::string &key_path = o.key_path, &pack_path = o.pack_path, &out_path = o.out_path;
  const models::KeyPair k = models::key_pair_from_json(read_json(key_path), key_path);
  if (!models::pack_checksum_matches(pack))
    throw std::runtime_error(pack_path +
                             ": field 'checksum': does not match the content; "
                             "refusing to sign it");
  const std::string out = out_path.empty() ? pack_path : out_path;
  ident::write_file_atomically(out, models::sign_pack(pack, k).dump(2) + "\n");
  std::cout << "signed " << out << " with key " << models::to_hex(k.public_key.data(), 8)
            << "...\n";
  return 0;
}

int verify(const Options& o, const nlohmann::json& pack) {
  const std::string &key_path = o.key_path, &pack_path = o.pack_path;
  const bool json = o.json;
  const models::PublicKey key = models::public_key_from_json(read_json(key_path), key_path);
  if (!models::pack_checksum_matches(pack))
    return cli::report_failure(json, "axo-pack",
                               pack_path + ": field 'checksum': does not match the content",
                               cli::kBadInput);
  const models::SignatureStatus st = models::pack_signature_status(pack, key);
  if (st != models::SignatureStatus::valid)
    return cli::report_failure(json, "axo-pack",
                               pack_path + ": field 'signature': " + models::to_string(st),
                               cli::kBadInput);
  if (json) {
    cli::print_json({{"pack", pack_path},
                     {"checksum", pack["checksum"]},
                     {"checksum_ok", true},
                     {"signature", models::to_string(st)},
                     {"public_key", models::to_hex(key.data(), key.size())}});
    return 0;
  }
  std::cout << pack_path << ": checksum matches, valid signature by "
            << models::to_hex(key.data(), 8) << "...\n";
  return 0;
}

int inspect(const Options& o, const nlohmann::json& pack) {
  const std::string& pack_path = o.pack_path;
  const bool json = o.json;
  const models::SignatureStatus st = models::pack_signature_status(pack);
  const models::PackEnvelope e = models::read_envelope(pack);  // read_pack_file checked it
  if (json) {
    nlohmann::json j = {{"pack", pack_path},    {"kind", models::to_string(e.kind)},
                        {"created", e.created}, {"checksum", e.checksum},
                        {"checksum_ok", true},  {"signature", models::to_string(st)}};
    if (st == models::SignatureStatus::valid) j["public_key"] = pack["signature"]["public_key"];
    cli::print_json(j);
    return 0;
  }
  std::cout << pack_path << ": kind " << models::to_string(e.kind) << ", created "
            << (e.created.empty() ? "?" : e.created) << ", checksum matches, "
            << models::to_string(st);
  if (st == models::SignatureStatus::valid)
    std::cout << " by " << pack["signature"]["public_key"].get<std::string>().substr(0, 16)
              << "...";
  std::cout << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"axo-pack: Ed25519 keys and signatures for parameter packs (libsodium)"};
  app.require_subcommand(1);
  Options o;
  auto* keygen_cmd = app.add_subcommand(
      "keygen", "A new key pair: KEY (secret, mode 0600) and KEY.pub (public, for the runtime)");
  keygen_cmd->add_option("--out", o.key_out, "Secret key file to create")->required();
  auto* sign_cmd = app.add_subcommand("sign", "Sign a pack (after verifying its checksum)");
  sign_cmd->add_option("--key", o.key_path, "Secret key file")
      ->required()
      ->check(CLI::ExistingFile);
  sign_cmd->add_option("pack", o.pack_path, "Pack to sign")->required()->check(CLI::ExistingFile);
  sign_cmd->add_option("--out", o.out_path, "Signed pack (default: replace PACK, atomically)");
  auto* verify_cmd = app.add_subcommand(
      "verify", "Exit 0 when the checksum matches and the pack is signed by the key");
  verify_cmd->add_option("--public-key", o.key_path, "Public key file")
      ->required()
      ->check(CLI::ExistingFile);
  verify_cmd->add_option("pack", o.pack_path, "Pack to verify")
      ->required()
      ->check(CLI::ExistingFile);
  auto* inspect_cmd = app.add_subcommand("inspect", "Kind, checksum and signature of a pack");
  inspect_cmd->add_option("pack", o.pack_path, "Pack")->required()->check(CLI::ExistingFile);
  cli::add_json_flag(*verify_cmd, o.json);
  cli::add_json_flag(*inspect_cmd, o.json);
  app.footer(cli::exit_codes_footer());
  cli::add_version_flag(app, "axo-pack");
  if (const int code = cli::parse(app, argc, argv); code >= 0) return code;
  try {
    if (keygen_cmd->parsed()) return keygen(o);
    const nlohmann::json pack = ident::read_pack_file(o.pack_path);
    if (sign_cmd->parsed()) return sign(o, pack);
    if (verify_cmd->parsed()) return verify(o, pack);
    if (inspect_cmd->parsed()) return inspect(o, pack);
  } catch (const std::exception& e) {
    return cli::report_failure(o.json, "axo-pack", e.what(), cli::kBadInput);
  }
  return 0;
}
