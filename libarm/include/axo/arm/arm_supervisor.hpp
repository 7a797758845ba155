// The supervisor: what stops the drivers when the control process itself cannot.
//
// No process can catch SIGKILL or the OOM killer. So axo-arm runs its control loop in a child
// process and keeps the parent as a supervisor: the parent opened (and locked) the device before
// the fork, so it holds it too, and it does nothing but wait for the child. The moment the child
// ends, for any reason, the parent writes the zero frame (arm_signals.hpp) and exits with the
// child's code, or with 2 when the child was killed by a signal. SIGINT, SIGTERM, SIGHUP and the
// fatal signals sent to the parent are passed on to the child (which stops in its orderly way);
// if the parent itself is killed, the child gets SIGTERM (PR_SET_PDEATHSIG) and stops.
//
// What this cannot cover, on a board without a watchdog: both processes killed at once (a kill of
// the process group with SIGKILL), the computer losing power or its kernel stopping, the USB cable
// pulled, the board's firmware hanging. Only hardware covers those: an emergency stop switch in
// series with the ESCON enable lines, and a watchdog that drops the enables when no command has
// arrived for 50 ms (in the board's firmware, or a retriggerable monostable on the serial line).
#pragma once

#include <functional>
#include <string>

#include "axo/arm/arm_signals.hpp"

namespace axo::arm {

/// Forks; the child calls `control` and ends with its code (flushing stdio, no destructors of the
/// parent's objects); the parent supervises as above and returns its exit code. `say` gets the
/// parent's messages (the child's pid at start, how the child ended). Throws std::runtime_error
/// when fork fails (before anything was commanded).
int run_supervised(const ZeroFrame& frame, const std::function<int()>& control,
                   const std::function<void(const std::string&)>& say);

}  // namespace axo::arm
