#include "axo/ident/optim/solver_logging.hpp"

#include <glog/logging.h>

namespace axo::ident {

void quiet_solver_logging() { FLAGS_minloglevel = 3; }

}  // namespace axo::ident
