// NLopt's COBYLA (the thesis's alternative to PSO) as an algorithm of a method (methods.hpp): a
// local derivative-free search from a seeded uniform point in the bounds, the problem's violation
// given to COBYLA as one inequality constraint. Where the problem is undefined (its objective is
// not finite), COBYLA sees 1e12 (1 + violation), so it walks back. A stopped run keeps no state.
#pragma once

#include "axo/ident/optim/optimizer.hpp"

namespace axo::ident {

class NloptCobyla final : public Optimizer {
 public:
  /// Throws std::invalid_argument unless evaluations >= 1.
  explicit NloptCobyla(long evaluations);
  std::string name() const override { return "nlopt-cobyla"; }
  std::string description() const override { return "NLopt COBYLA"; }
  std::string label() const override { return "NLopt COBYLA"; }
  nlohmann::json settings() const override { return {{"evaluations", evaluations_}}; }
  double budget() const override { return static_cast<double>(evaluations_); }
  std::string budget_unit() const override { return "evaluations"; }
  OptimizerResult minimize(const Problem& problem, const OptimizerRun& run) const override;

 private:
  long evaluations_;
};

}  // namespace axo::ident
