// One libFuzzer entry point per reader (chosen at compile time, fuzz/CMakeLists.txt): the bytes
// go into a file and through the reader the tools call. Any crash, hang, leak or sanitizer report
// is a finding; so is an exception other than the readers' typed errors (InputError, PackError),
// or one without a message.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "axo/ident/controller_log.hpp"
#include "axo/ident/input_error.hpp"
#include "axo/ident/input_log.hpp"
#include "axo/ident/kincom_export.hpp"
#include "axo/ident/motor_log.hpp"
#include "axo/ident/myo_log.hpp"
#include "axo/ident/provenance.hpp"
#include "axo/ident/session_manifest.hpp"
#include "axo/runtime/arm_runtime_config.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"

namespace {

const std::string& scratch() {
  static const std::string path = "/dev/shm/axo-fuzz-" + std::to_string(::getpid()) + ".input";
  return path;
}

void must_say_why(const std::exception& e) {
  if (std::string(e.what()).empty()) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratch();
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  try {
#if defined(AXO_FUZZ_MOTOR_LOG)
    (void)axo::ident::read_motor_log(path);
#elif defined(AXO_FUZZ_INPUT_LOG)
    (void)axo::ident::read_input_log(path);
#elif defined(AXO_FUZZ_CONTROLLER_LOG)
    (void)axo::ident::read_controller_log(path);
#elif defined(AXO_FUZZ_MYO_EMG)
    (void)axo::ident::read_myo_emg(path);
#elif defined(AXO_FUZZ_MYO_IMU)
    (void)axo::ident::read_myo_imu(path);
#elif defined(AXO_FUZZ_KINCOM_EXPORT)
    (void)axo::ident::read_kincom_export(path);
#elif defined(AXO_FUZZ_SESSION_MANIFEST)
    (void)axo::ident::read_session_manifest(path);
#elif defined(AXO_FUZZ_PACK)
    const nlohmann::json pack = axo::ident::read_pack_file(path);
    // Every loader the runtime has, whatever the pack's kind claims.
    try {
      (void)axo::runtime::load_muscle_pack(pack, path);
    } catch (const axo::runtime::PackError& e) {
      must_say_why(e);
    }
    try {
      (void)axo::runtime::load_arm_pack(pack, path);
    } catch (const axo::runtime::PackError& e) {
      must_say_why(e);
    }
    try {
      axo::models::ArmLinks links{};
      (void)axo::runtime::load_joint_motor_packs(pack, pack, links, path);
    } catch (const axo::runtime::PackError& e) {
      must_say_why(e);
    }
#else
#error "define one AXO_FUZZ_<READER>"
#endif
  } catch (const axo::ident::InputError& e) {
    must_say_why(e);
  }
  return 0;
}
