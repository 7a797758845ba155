// Loads an arm pack with the installed runtime and encodes one command for the ESCON board:
// prints the pack's checksum and the command, exits 0.
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "axo/arm/arm_link_config.hpp"
#include "axo/arm/escon_protocol.hpp"
#include "axo/runtime/arm_runtime_config.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer ARM_PACK\n");
    return 2;
  }
  std::ifstream in(argv[1]);
  const auto cfg = axo::runtime::load_arm_pack(nlohmann::json::parse(in), argv[1]);
  const auto link =
      axo::arm::arm_link_config_from_json(axo::arm::default_arm_link_json(), "defaults");
  std::printf("%s %s\n", cfg->checksum.c_str(),
              axo::arm::encode_escon_command(axo::arm::encode_currents(link, {1.0, 0.5})).c_str());
  return 0;
}
