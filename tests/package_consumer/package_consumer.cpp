// Reads a motor log with the installed axo::ident and evaluates the friction of the bundled truth
// pack with axo::models: prints the log's sample count and the friction torque at 100 rad/s.
#include <cstdio>

#include "axo/ident/io/motor_log.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/models/friction.hpp"
#include "axo/models/pack/motor_parameters.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: package_consumer MOTOR_LOG ARM_PACK\n");
    return 2;
  }
  const auto log = axo::ident::read_motor_log(argv[1]);
  const auto arm =
      axo::models::arm_parameters_from_json(axo::ident::read_pack_file(argv[2])["parameters"]);
  const auto& f = arm.joint[1].motor.friction;
  std::printf("%zu samples; elbow friction at 100 rad/s %.6f N m\n", log.time_s.size(),
              axo::models::friction_torque_motor_side_Nm(f, 100.0));
  return 0;
}
