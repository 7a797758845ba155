// Ceres' side of interrupt.hpp (private to libident): an iteration callback that aborts the solve
// when a stop was requested, so a fit stops within one iteration; the caller then throws
// Interrupted rather than reporting the aborted solve as a failure.
#pragma once

#include <ceres/iteration_callback.h>

#include "axo/ident/run/interrupt.hpp"

namespace axo::ident {

class StopOnRequest final : public ceres::IterationCallback {
 public:
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return stop_requested() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }
};

}  // namespace axo::ident
