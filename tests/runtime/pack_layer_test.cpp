// The typed pack layer on its own (libmodels only: runs in the runtime-only build and under
// qemu-arm): the envelope's seal and check, each per-kind codec's round trip and every refusal,
// and the parameter tables the codecs read.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <string>

#include "axo/models/hill_parameter_table.hpp"
#include "axo/models/pack/motor_parameter_table.hpp"
#include "axo/models/pack/motor_parameters.hpp"
#include "axo/models/pack/muscle_parameters.hpp"
#include "axo/models/pack/pack_envelope.hpp"

using namespace axo::models;

namespace {

/// The field a refusal names ("" when the document as a whole is refused), or "(accepted)".
template <class F>
std::string refused_field(F&& f) {
  try {
    f();
  } catch (const FieldError& e) {
    return e.field();
  }
  return "(accepted)";
}

template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const FieldError& e) {
    return e.message();
  }
  return "(accepted)";
}

PackEnvelope an_envelope(PackKind kind) {
  PackEnvelope e;
  e.kind = kind;
  e.created = "2026-12-15T00:00:00Z";
  e.tool = {"axo-fit-motor", "0.1.0", "axo-fit-motor joint --joint elbow a.log"};
  e.inputs = {{"a.log", std::string(64, 'a')}, {"b.log", std::string(64, 'b')}};
  return e;
}

/// The bundled dataset's ground truth (its arm parameters are the reference values).
ArmParameters truth_arm() {
  std::ifstream in(AXO_TEST_SOURCE_DIR "/datasets/synthetic/truth.pack.json");
  return arm_parameters_from_json(nlohmann::json::parse(in).at("parameters"));
}

MuscleSetParameters two_muscles() {
  MuscleSetParameters p;
  p.model = "2-muscle";
  p.emg_rate_Hz = 80.0;
  // Admissible values inside the bounds (both poles negative, L_max > L_CE0 + L_ts).
  const double biceps[13] = {-0.62, -0.55, 0.27, 0.04, 581,  191, 323,
                             4293,  0.95,  2.91, 1.61, 0.54, 0.75};
  const double triceps[13] = {-0.92, -0.74, 0.62,  0.03, 740,  250, 236,
                              6122,  0.63,  16.61, 4.36, 0.93, 0.38};
  p.muscles.push_back({{Muscle::biceps, hill_parameters_from(biceps)}, 0, 4});
  p.muscles.push_back({{Muscle::triceps, hill_parameters_from(triceps)}, 0, 8});
  return p;
}

}  // namespace

TEST(PackEnvelope, SealThenReadGivesTheEnvelopeBackAndAChecksumOfTheContent) {
  const nlohmann::json pack = seal(an_envelope(PackKind::arm), {{"parameters", {{"x", 1}}}});
  EXPECT_EQ(pack["checksum"], pack_checksum(pack));
  const PackEnvelope e = read_envelope(pack, PackKind::arm);
  EXPECT_EQ(e.format, "axo-pack");
  EXPECT_EQ(e.version, 1);
  EXPECT_EQ(e.kind, PackKind::arm);
  EXPECT_EQ(e.created, "2026-12-15T00:00:00Z");
  EXPECT_EQ(e.tool.name, "axo-fit-motor");
  EXPECT_EQ(e.tool.command, "axo-fit-motor joint --joint elbow a.log");
  ASSERT_EQ(e.inputs.size(), 2u);
  EXPECT_EQ(e.inputs[1].path, "b.log");
  EXPECT_EQ(e.inputs[1].sha256, std::string(64, 'b'));
  EXPECT_EQ(e.checksum, pack["checksum"]);
  EXPECT_FALSE(e.signature);
  EXPECT_EQ(pack["parameters"]["x"], 1);
}

TEST(PackEnvelope, APackFromBeforeProvenanceWasRecordedStillReads) {
  // The wearer truth packs written before the pack layer had no created, no inputs and no
  // command: they load.
  const nlohmann::json old = seal_pack({{"format", "axo-pack"},
                                        {"version", 1},
                                        {"kind", "muscle"},
                                        {"tool", {{"name", "axo-simulate"}, {"version", "0.1.0"}}},
                                        {"parameters", {{"model", "2-muscle"}}}});
  const PackEnvelope e = read_envelope(old, PackKind::muscle);
  EXPECT_EQ(e.created, "");
  EXPECT_TRUE(e.inputs.empty());
  EXPECT_EQ(e.tool.name, "axo-simulate");
}

TEST(PackEnvelope, EachRefusalNamesItsField) {
  const nlohmann::json good = seal(an_envelope(PackKind::muscle), {{"parameters", {}}});
  auto with = [&](const char* key, const nlohmann::json& v) {
    nlohmann::json p = good;
    p[key] = v;
    return seal_pack(p);
  };
  EXPECT_EQ(refusal([&] { read_envelope(nlohmann::json::array()); }),
            "a pack must be a JSON object");
  EXPECT_EQ(refusal([&] { read_envelope(with("format", "other")); }),
            "field 'format': expected \"axo-pack\"");
  EXPECT_EQ(refusal([&] { read_envelope(with("version", 2)); }),
            "field 'version': only version 1 is known");
  EXPECT_EQ(refused_field([&] { read_envelope(with("kind", "wrist")); }), "kind");
  EXPECT_EQ(refused_field([&] { read_envelope(with("kind", 7)); }), "kind");
  EXPECT_EQ(refusal([&] { read_envelope(good, PackKind::arm); }),
            "field 'kind': expected 'arm', found 'muscle'");
  nlohmann::json unsealed = good;
  unsealed.erase("checksum");
  EXPECT_EQ(refusal([&] { read_envelope(unsealed); }),
            "field 'checksum': missing (an unsealed pack is refused)");
  nlohmann::json edited = good;
  edited["created"] = "2030-01-01T00:00:00Z";
  EXPECT_EQ(refusal([&] { read_envelope(edited); }),
            "field 'checksum': does not match the pack's content (edited or damaged)");
  EXPECT_EQ(refused_field([&] { read_envelope(with("tool", "axo")); }), "tool");
  EXPECT_EQ(refused_field([&] {
              read_envelope(with("inputs", nlohmann::json::array({{{"path", 3}}})));
            }),
            "inputs[0].path");
  EXPECT_EQ(refused_field([&] { read_envelope(with("created", 5)); }), "created");
}

TEST(PackEnvelope, KindsRoundTripThroughTheirNames) {
  for (PackKind k : {PackKind::joint_motor, PackKind::arm, PackKind::muscle})
    EXPECT_EQ(parse_pack_kind(to_string(k)), k);
  EXPECT_STREQ(to_string(PackKind::joint_motor), "joint-motor");
  EXPECT_THROW(parse_pack_kind("joint_motor"), FieldError);
}

TEST(MotorCodec, JointAndArmParametersRoundTripExactly) {
  const ArmParameters a = truth_arm();
  const ArmParameters b = arm_parameters_from_json(to_json(a));
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(b.joint[k].joint, a.joint[k].joint);
    for (const MotorParameterInfo& f : kJointMotorParameterTable)
      EXPECT_EQ(f.get(b.joint[k]), f.get(a.joint[k])) << f.name;
    EXPECT_EQ(b.joint[k].friction_current.sigma_s_per_rad,
              a.joint[k].motor.friction.sigma_s_per_rad);
    for (const LinkParameterInfo& f : kLinkParameterTable)
      EXPECT_EQ(b.links.link[k].*f.member, a.links.link[k].*f.member) << f.name;
  }
  EXPECT_EQ(b.links.gravity_m_s2, a.links.gravity_m_s2);
  const JointMotorParameters e = joint_parameters_from_json(to_json(a.joint[1]));
  EXPECT_EQ(e.joint, JointId::elbow);
  EXPECT_EQ(e.motor.torque_constant_Nm_per_A, a.joint[1].motor.torque_constant_Nm_per_A);
}

TEST(MotorCodec, EveryMissingOrMistypedFieldIsNamed) {
  const nlohmann::json good = to_json(truth_arm().joint[0]);
  for (const MotorParameterInfo& f : kJointMotorParameterTable) {
    nlohmann::json j = good;
    j.erase(f.name);
    EXPECT_EQ(refusal([&] { joint_parameters_from_json(j); }),
              "field 'parameters." + std::string(f.name) + "': missing");
    j[f.name] = "1.0";
    EXPECT_EQ(refusal([&] { joint_parameters_from_json(j); }),
              "field 'parameters." + std::string(f.name) + "': expected a number");
  }
  nlohmann::json j = good;
  j["joint"] = "wrist";
  EXPECT_EQ(refused_field([&] { joint_parameters_from_json(j); }), "parameters.joint");
  nlohmann::json arm = to_json(truth_arm());
  arm["joints"]["elbow"]["joint"] = "shoulder";
  EXPECT_EQ(refusal([&] { arm_parameters_from_json(arm); }),
            "field 'parameters.joints.elbow.joint': says shoulder");
  arm = to_json(truth_arm());
  arm["links"].erase(1);
  EXPECT_EQ(refused_field([&] { arm_parameters_from_json(arm); }), "parameters.links");
}

TEST(MotorCodec, EachRangeOfTheTableIsWhereTheCheckDrawsTheLine) {
  const JointMotorParameters good = truth_arm().joint[0];
  EXPECT_EQ(refusal([&] { check_in_range(good, "p"); }), "(accepted)");
  int checked = 0;
  for (const MotorParameterInfo& f : kJointMotorParameterTable) {
    if (!f.range_checked()) continue;
    ++checked;
    for (double v : {f.lower, f.upper}) {
      JointMotorParameters p = good;
      f.set(p, v);
      EXPECT_EQ(refusal([&] { check_in_range(p, "p"); }), "(accepted)") << f.name << " " << v;
    }
    for (double v : {f.lower == 0 ? -1e-9 : f.lower * 0.99, f.upper * 1.01}) {
      JointMotorParameters p = good;
      f.set(p, v);
      EXPECT_EQ(refused_field([&] { check_in_range(p, "p"); }), "p." + std::string(f.name)) << v;
    }
  }
  EXPECT_EQ(checked, 6);
  ArmLinks links = truth_arm().links;
  links.link[1].mass_kg = 50;
  EXPECT_EQ(refused_field([&] { check_in_range(links, "parameters"); }), "parameters.links[1].m");
}

TEST(MuscleCodec, AMuscleSetRoundTripsExactly) {
  const MuscleSetParameters a = two_muscles();
  const nlohmann::json j = to_json(a);
  EXPECT_EQ(j["torque_rate_hz"].dump(), "100");  // written as packs always had it
  const MuscleSetParameters b = muscle_set_from_json(j);
  EXPECT_EQ(b.model, "2-muscle");
  EXPECT_EQ(b.emg_mode, "causal");
  EXPECT_EQ(b.emg_rate_Hz, 80.0);
  EXPECT_EQ(b.geometry, MuscleGeometry::excursion);
  ASSERT_EQ(b.muscles.size(), 2u);
  for (std::size_t m = 0; m < 2; ++m) {
    EXPECT_EQ(b.muscles[m].spec.muscle, a.muscles[m].spec.muscle);
    EXPECT_EQ(b.muscles[m].band, a.muscles[m].band);
    EXPECT_EQ(b.muscles[m].pod, a.muscles[m].pod);
    for (const HillParameterInfo& f : kHillParameterTable)
      EXPECT_EQ(b.muscles[m].spec.hill.*f.member, a.muscles[m].spec.hill.*f.member) << f.name;
  }
}

TEST(MuscleCodec, EachRefusalNamesItsField) {
  const nlohmann::json good = to_json(two_muscles());
  for (const HillParameterInfo& f : kHillParameterTable) {
    nlohmann::json j = good;
    j["muscles"][1][f.name] = f.upper + 1;
    EXPECT_EQ(refused_field([&] { muscle_set_from_json(j); }),
              std::string("parameters.muscles[1].") + f.name);
    j["muscles"][1].erase(f.name);
    EXPECT_EQ(refusal([&] { muscle_set_from_json(j); }),
              std::string("field 'parameters.muscles[1].") + f.name + "': missing");
  }
  auto refused_after = [&](auto edit) {
    nlohmann::json j = good;
    edit(j);
    return refused_field([&] { muscle_set_from_json(j); });
  };
  EXPECT_EQ(refused_after([](auto& j) { j["muscles"][0]["L_max_mm"] = 400; }),
            "parameters.muscles[0].L_max_mm");  // below L_CE0 + L_ts
  EXPECT_EQ(refused_after([](auto& j) {
              j["muscles"][0]["C1"] = 0.42;  // the thesis's own biceps poles
              j["muscles"][0]["C2"] = -0.87;
            }),
            "parameters.muscles[0].C1");
  EXPECT_EQ(refused_after([](auto& j) { j["muscles"][0]["channel"]["pod"] = 9; }),
            "parameters.muscles[0].channel.pod");
  EXPECT_EQ(refused_after([](auto& j) { j["muscles"][0]["channel"]["band"] = 2; }),
            "parameters.muscles[0].channel.band");
  EXPECT_EQ(refused_after([](auto& j) { j["muscles"][0]["name"] = "deltoid"; }),
            "parameters.muscles[0].name");
  EXPECT_EQ(refused_after([](auto& j) { j["muscles"] = nlohmann::json::array(); }),
            "parameters.muscles");
  EXPECT_EQ(refused_after([](auto& j) { j["geometry"] = "spline"; }), "parameters.geometry");
  EXPECT_EQ(refused_after([](auto& j) { j["emg_mode"] = "offline"; }), "parameters.emg_mode");
  EXPECT_EQ(refused_after([](auto& j) { j["emg_rate_hz"] = "80"; }), "parameters.emg_rate_hz");
}

TEST(HillParameterTable, NamesOrderBoundsAndMembersAreConsistent) {
  std::set<std::string> names;
  std::vector<double HillParameters::*> members;
  for (std::size_t k = 0; k < kHillParameterCount; ++k) {
    const HillParameterInfo& f = kHillParameterTable[k];
    EXPECT_EQ(static_cast<std::size_t>(f.id), k) << f.name;
    EXPECT_LT(f.lower, f.upper) << f.name;
    names.insert(f.name);
    for (auto* seen = members.data(); seen != members.data() + members.size(); ++seen)
      EXPECT_NE(*seen, f.member) << f.name << " shares a member";
    members.push_back(f.member);
  }
  EXPECT_EQ(names.size(), kHillParameterCount);
  EXPECT_EQ(members.size(), kHillParameterCount);  // each field of HillParameters exactly once
  EXPECT_EQ(sizeof(HillParameters), kHillParameterCount * sizeof(double));
  EXPECT_EQ(hill_index(2, HillParameter::L_CE0), 2 * 13 + 5u);
  double block[13], back[13];
  for (std::size_t k = 0; k < 13; ++k) block[k] = 0.5 + static_cast<double>(k);
  const HillParameters h = hill_parameters_from(block);
  EXPECT_EQ(h.L_CE0_mm, block[5]);
  EXPECT_EQ(h.d_s, block[3]);
  write_hill_parameters(h, back);
  for (std::size_t k = 0; k < 13; ++k) EXPECT_EQ(back[k], block[k]);
}
