#include "axo/ident/optim/optimizer.hpp"

namespace axo::ident {

std::string Optimizer::describe_state(const nlohmann::json&) const { return label(); }

}  // namespace axo::ident
