// One libFuzzer entry point per reader (chosen at compile time, fuzz/CMakeLists.txt): the bytes
// go into a file and through the reader the tools call (axo-arm's too: the board's stream, the
// link configuration, the trajectory file, live EMG rows). Any crash, hang, leak or sanitizer
// report is a finding; so is an exception other than the readers' typed errors (InputError,
// PackError), or one without a message.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "axo/arm/arm_link_config.hpp"
#include "axo/arm/emg_source.hpp"
#include "axo/arm/escon_protocol.hpp"
#include "axo/arm/trajectory_check.hpp"
#include "axo/arm/trajectory_file.hpp"
#include "axo/ident/io/controller_log.hpp"
#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/input_log.hpp"
#include "axo/ident/io/kincom_export.hpp"
#include "axo/ident/io/motor_log.hpp"
#include "axo/ident/io/myo_log.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/io/session_manifest.hpp"
#include "axo/runtime/arm_runtime_config.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"
#include "axo/runtime/safety_limits.hpp"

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
#elif defined(AXO_FUZZ_ESCON_STREAM)
    // The board's byte stream as axo-arm parses it, and the board's side of the commands.
    axo::arm::EsconStreamParser parser;
    for (std::size_t i = 0; i < size; ++i) {
      const auto e = parser.feed(static_cast<char>(data[i]));
      if (e.kind == axo::arm::EsconStreamParser::Event::Kind::error && e.error.empty())
        __builtin_trap();
    }
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    for (const auto fw :
         {axo::arm::EsconFirmware::late_2016, axo::arm::EsconFirmware::early_2016}) {
      const std::size_t n = axo::arm::escon_command_length(fw);
      for (std::size_t i = 0; i + n <= size; ++i) {
        // A command that decodes strictly encodes back to itself, and the firmware reads it as
        // the strict decoder does; whatever the firmware reads is within the pins' ranges.
        const std::string_view one = text.substr(i, n);
        const auto c = axo::arm::decode_escon_command(one, fw);
        const axo::arm::EsconCommand as_read =
            axo::arm::parse_command_as_firmware(one.substr(1), fw);
        if (c && (axo::arm::encode_escon_command(*c, fw) != one || !(*c == as_read)))
          __builtin_trap();
        for (int k = 0; k < 2; ++k)
          if (as_read.on[k] < 0 || as_read.on[k] > 1 || as_read.dir[k] < 0 || as_read.dir[k] > 1 ||
              as_read.pwm[k] < 0 || as_read.pwm[k] > 255)
            __builtin_trap();
      }
    }
#elif defined(AXO_FUZZ_LINK_CONFIG)
    try {
      (void)axo::arm::arm_link_config_with_patch(axo::ident::read_pack_file(path), path);
    } catch (const axo::arm::LinkConfigError& e) {
      must_say_why(e);
    }
#elif defined(AXO_FUZZ_TRAJECTORY)
    try {
      const axo::arm::JointTrajectory t = axo::arm::read_trajectory_file(path);
      const auto r = t.at(0.5 * (t.start_s() + t.end_s()));
      if (!std::isfinite(r[0].theta_rad + r[1].dtheta_rad_s + r[1].ddtheta_rad_s2))
        __builtin_trap();
      // What the check accepts stays within the limits wherever it is sampled: on a grid finer
      // than the control period and offset from it (the check's closed-form segment extremes).
      static const axo::arm::TrajectoryLimits lim =
          axo::arm::arm_link_config_from_json(axo::arm::default_arm_link_json(), "defaults")
              .trajectory;
      axo::arm::check_trajectory(t, lim, 0.010, path);
      const double span = t.end_s() - t.start_s();
      const long n = std::clamp(static_cast<long>(span / 3.7e-4), 64L, 20000L);
      {
        for (long k = 0; k <= n; ++k) {
          const auto q = t.at(t.start_s() + span * (static_cast<double>(k) + 0.37) / n);
          for (int j = 0; j < 2; ++j) {
            const auto& L = axo::runtime::kSafetyLimits[j];
            const double tol = 1e-9;
            if (q[j].theta_rad < L.min_angle_rad + lim.range_margin_rad - tol ||
                q[j].theta_rad > L.max_angle_rad - lim.range_margin_rad + tol ||
                std::abs(q[j].dtheta_rad_s) > lim.max_speed_rad_s[j] * (1 + tol) + tol ||
                std::abs(q[j].ddtheta_rad_s2) > lim.max_acceleration_rad_s2[j] * (1 + tol) + tol)
              __builtin_trap();
          }
        }
      }
    } catch (const axo::arm::TrajectoryError& e) {
      must_say_why(e);
    }
#elif defined(AXO_FUZZ_EMG_ROW)
    // Live EMG rows as axo-arm reads them from a Myo bridge.
    axo::arm::EmgSource src(path, 0);
    std::size_t rows = 0;
    src.poll([&](const axo::arm::EmgRow& r) {
      ++rows;
      for (int p : r.pods)
        if (p < -128 || p > 127) __builtin_trap();
      if (!std::isfinite(r.time_s)) __builtin_trap();
    });
    if (rows != src.rows_read() && rows < 1024) __builtin_trap();
#else
#error "define one AXO_FUZZ_<READER>"
#endif
  } catch (const axo::ident::InputError& e) {
    must_say_why(e);
  }
  return 0;
}
