// Signed packs: the runtime with a trusted key refuses unsigned packs, packs signed by
// another key and packs changed after signing (one byte, resealed or not); axo-pack keygen, sign,
// verify and inspect as a user runs them.
#include "axo/models/pack/pack_signature.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/models/pack/pack_checksum.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"
#include "support/golden.hpp"
#include "support/process.hpp"

using namespace axo;
namespace fs = std::filesystem;

namespace {

const std::string kTruth =
    (test::source_dir() / "datasets/synthetic/wearer/truth.pack.json").string();

std::string refusal(const nlohmann::json& pack, const runtime::PackTrust& trust) {
  try {
    runtime::load_muscle_pack(pack, "p.json", trust);
  } catch (const runtime::PackError& e) {
    return e.what();
  }
  return "loaded";
}

int run(const std::string& args, std::string* out = nullptr) {
  const auto r = axo::test::run_command(axo::test::app("axo-pack ") + args);
  if (out) *out = r.output;
  return r.status;
}

}  // namespace

TEST(PackSignature, TheRuntimeLoadsOnlyPacksSignedByTheTrustedKey) {
  const nlohmann::json pack = ident::read_pack_file(kTruth);
  const models::KeyPair ours = models::generate_key_pair(), theirs = models::generate_key_pair();
  const runtime::PackTrust trust{ours.public_key};
  // Without a key the runtime takes any sealed pack; with one, only ours.
  EXPECT_EQ(refusal(pack, {}), "loaded");
  EXPECT_NE(refusal(pack, trust).find("field 'signature': unsigned"), std::string::npos);
  const nlohmann::json signed_pack = models::sign_pack(pack, ours);
  EXPECT_EQ(refusal(signed_pack, trust), "loaded");
  EXPECT_EQ(models::pack_signature_status(signed_pack, ours.public_key),
            models::SignatureStatus::valid);
  EXPECT_NE(refusal(models::sign_pack(pack, theirs), trust).find("signed by another key"),
            std::string::npos);
  // One changed value: the checksum catches it; resealed, the signature does.
  nlohmann::json changed = signed_pack;
  changed["parameters"]["muscles"][0]["F_CEmax"] = 1512.0;
  EXPECT_NE(refusal(changed, trust).find("field 'checksum'"), std::string::npos);
  EXPECT_NE(refusal(models::seal_pack(changed), trust).find("signature does not verify"),
            std::string::npos);
  // A signature with its public key swapped for the trusted one does not verify either.
  nlohmann::json forged = models::sign_pack(pack, theirs);
  forged["signature"]["public_key"] = models::to_hex(ours.public_key.data(), 32);
  EXPECT_NE(refusal(models::seal_pack(forged), trust).find("signature does not verify"),
            std::string::npos);
  nlohmann::json malformed = signed_pack;
  malformed["signature"]["value"] = "zz";
  EXPECT_NE(refusal(models::seal_pack(malformed), trust).find("malformed"), std::string::npos);
}

TEST(PackSignature, OneFlippedByteAnywhereInTheSignedTextIsRefused) {
  const models::KeyPair k = models::generate_key_pair();
  const nlohmann::json signed_pack = models::sign_pack(ident::read_pack_file(kTruth), k);
  // Change every leaf of the signed text in turn (a string's first byte flipped, a number's
  // last digit moved, a boolean negated) and reseal: the signature must fail each time.
  const nlohmann::json flat = signed_pack.flatten();
  int checked = 0;
  for (auto it = flat.begin(); it != flat.end(); ++it) {
    if (it.key() == "/checksum" || it.key().rfind("/signature", 0) == 0) continue;
    nlohmann::json f = flat;
    nlohmann::json& v = f[it.key()];
    if (v.is_string() && !v.get<std::string>().empty()) {
      std::string t = v;
      t[0] = static_cast<char>(t[0] ^ 1);
      v = t;
    } else if (v.is_number_integer()) {
      v = v.get<long long>() + 1;
    } else if (v.is_number()) {
      v = v.get<double>() * (1 + 1e-15) + 1e-300;
    } else if (v.is_boolean()) {
      v = !v.get<bool>();
    } else {
      continue;
    }
    EXPECT_EQ(models::pack_signature_status(models::seal_pack(f.unflatten()), k.public_key),
              models::SignatureStatus::invalid)
        << it.key();
    ++checked;
  }
  EXPECT_GE(checked, 50);
}

TEST(PackSignature, KeyFilesRoundTripAndAreChecked) {
  const models::KeyPair k = models::generate_key_pair();
  const models::KeyPair back = models::key_pair_from_json(models::secret_key_json(k), "k");
  EXPECT_EQ(back.public_key, k.public_key);
  EXPECT_EQ(back.secret_key, k.secret_key);
  EXPECT_EQ(models::public_key_from_json(models::public_key_json(k.public_key), "k.pub"),
            k.public_key);
  nlohmann::json bad = models::secret_key_json(k);
  bad["public_key"] = models::to_hex(models::generate_key_pair().public_key.data(), 32);
  EXPECT_THROW(models::key_pair_from_json(bad, "k"), std::invalid_argument);
  EXPECT_THROW(models::key_pair_from_json(models::public_key_json(k.public_key), "k.pub"),
               std::invalid_argument);
  nlohmann::json short_key = models::public_key_json(k.public_key);
  short_key["public_key"] = "abcd";
  EXPECT_THROW(models::public_key_from_json(short_key, "k.pub"), std::invalid_argument);
}

TEST(PackSignature, AxoPackKeygenSignVerifyInspect) {
  const fs::path dir = fs::temp_directory_path() / ("axo-pack-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string key = (dir / "lab.key").string(), other = (dir / "other.key").string();
  const std::string pack = (dir / "wearer.pack.json").string();
  fs::copy_file(kTruth, pack);
  ASSERT_EQ(run("keygen --out " + key), 0);
  ASSERT_EQ(run("keygen --out " + other), 0);
  struct stat st {};
  ASSERT_EQ(::stat(key.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 077, 0u) << "the secret key must not be readable by others";
  EXPECT_NE(run("keygen --out " + key), 0) << "never overwrite a key";
  std::string out;
  EXPECT_NE(run("verify --public-key " + key + ".pub " + pack, &out), 0);
  EXPECT_NE(out.find("unsigned"), std::string::npos) << out;
  ASSERT_EQ(run("sign --key " + key + " " + pack), 0);
  EXPECT_EQ(run("verify --public-key " + key + ".pub " + pack, &out), 0) << out;
  EXPECT_NE(run("verify --public-key " + other + ".pub " + pack, &out), 0);
  EXPECT_NE(out.find("another key"), std::string::npos) << out;
  EXPECT_EQ(run("inspect " + pack, &out), 0);
  EXPECT_NE(out.find("valid signature"), std::string::npos) << out;
  // One byte changed in the file: refused, naming the checksum.
  std::string text;
  {
    std::ifstream in(pack);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto at = text.find("\"F_CEmax\": 1511");
  ASSERT_NE(at, std::string::npos);
  text[at + 12] = '2';
  std::ofstream(pack) << text;
  EXPECT_NE(run("verify --public-key " + key + ".pub " + pack, &out), 0);
  EXPECT_NE(out.find("checksum"), std::string::npos) << out;
  EXPECT_NE(run("sign --key " + key + " " + pack, &out), 0) << "never sign what does not verify";
  fs::remove_all(dir);
}

TEST(PackLoading, FieldsOfTheWrongTypeAreTypedErrorsNamingTheFile) {
  // Found by the pack fuzzer: "format": {} made nlohmann's value() throw its own type_error.
  const fs::path p = fs::temp_directory_path() / ("axo-wrongtype-" + std::to_string(::getpid()));
  std::ofstream(p) << R"({"format": {"a": 1}, "version": 1, "checksum": "x"})";
  try {
    ident::read_pack_file(p.string());
    ADD_FAILURE() << "accepted";
  } catch (const ident::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string() + ": field 'format'"), std::string::npos)
        << e.what();
  }
  fs::remove(p);
  // A sealed pack whose fields have other types: PackError, never nlohmann's exceptions.
  nlohmann::json pack = ident::read_pack_file(kTruth);
  pack["parameters"]["muscles"][0]["channel"]["band"] = "zero";
  EXPECT_NE(refusal(models::seal_pack(pack), {}).find("p.json"), std::string::npos);
  pack = ident::read_pack_file(kTruth);
  pack["kind"] = 7;
  EXPECT_NE(refusal(models::seal_pack(pack), {}).find("field 'kind'"), std::string::npos);
}
