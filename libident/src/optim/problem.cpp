#include "axo/ident/optim/problem.hpp"

#include <algorithm>
#include <thread>

namespace axo::ident {

bool better(const Evaluation& a, const Evaluation& b) noexcept {
  const bool fa = a.violation <= 0, fb = b.violation <= 0;
  if (fa && fb) return a.objective < b.objective;
  if (fa != fb) return fa;
  return a.violation < b.violation;
}

void evaluate_batched(const BatchBlackBox& f, std::size_t batch, int threads,
                      const std::vector<std::vector<double>>& x, std::vector<Evaluation>& out) {
  const std::size_t n = x.size(), batches = (n + batch - 1) / batch;
  const std::size_t T =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), batches);
  auto work = [&](std::size_t t) {
    std::vector<const double*> ptr(batch);
    for (std::size_t b = t; b < batches; b += T) {
      const std::size_t first = b * batch, count = std::min(batch, n - first);
      for (std::size_t k = 0; k < count; ++k) ptr[k] = x[first + k].data();
      f(ptr.data(), count, &out[first]);
    }
  };
  if (T <= 1) {
    work(0);
    return;
  }
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < T; ++t) pool.emplace_back(work, t);
  for (auto& th : pool) th.join();
}

double Problem::violation(const double* x) const {
  Evaluation e;
  evaluate(&x, 1, &e);
  return e.violation;
}

BatchBlackBox Problem::batch_black_box() const {
  return [this](const double* const* x, std::size_t count, Evaluation* out) {
    evaluate(x, count, out);
  };
}

}  // namespace axo::ident
