#include "axo/models/muscle_torque_model.hpp"

#include <stdexcept>

namespace axo::models {

MuscleTorqueModel::MuscleTorqueModel(const std::vector<MuscleSpec>& muscles, MuscleGeometry g,
                                     double Ts)
    : geometry_(g) {
  if (muscles.empty() || muscles.size() > kMaxMuscles)
    throw std::invalid_argument("MuscleTorqueModel: need 1 to 4 muscles");
  n_ = muscles.size();
  for (std::size_t m = 0; m < n_; ++m) {
    id_[m] = muscles[m].muscle;
    A_[m] = muscles[m].hill.A;
    excitation_[m].emplace(muscles[m].hill.C1, muscles[m].hill.C2, muscles[m].hill.d_s, Ts);
    hill_[m].emplace(muscles[m].hill, Ts);
  }
}

double MuscleTorqueModel::step(const std::array<double, kMaxMuscles>& psi, double elbow_deg,
                               double shoulder_deg) noexcept {
  double tau = 0.0;
  for (std::size_t m = 0; m < n_; ++m) {
    const double v = excitation_[m]->step(psi[m]);
    const double a = muscle_activation(v, A_[m]);
    const HillSample s =
        hill_[m]->step(a, length_change_mm(id_[m], elbow_deg, shoulder_deg, geometry_));
    last_a_[m] = a;
    last_F_[m] = s.F_N;
    tau += s.F_N * moment_arm_mm(id_[m], elbow_deg) / 1000.0;
  }
  return tau;
}

void MuscleTorqueModel::reset() noexcept {
  for (std::size_t m = 0; m < n_; ++m) {
    excitation_[m]->reset();
    hill_[m]->reset();
    last_a_[m] = last_F_[m] = 0.0;
  }
}

}  // namespace axo::models
