// axo._axo models: the physics (friction, the joint and arm simulators, the EMG chain, the muscle
// torque model) and the runtime's estimator and controller, the very code the arm runs, so a
// controller change can be tried in a notebook. Parameters come from packs (dicts as load_pack
// gives them), checked by the runtime's own loaders.
#include "axo/ident/sim/arm_simulation.hpp"
#include "axo/ident/sim/joint_simulation.hpp"
#include "axo/models/emg_chain.hpp"
#include "axo/models/friction.hpp"
#include "axo/models/pack/motor_parameters.hpp"
#include "axo/runtime/arm_runtime_config.hpp"
#include "axo/runtime/computed_torque_controller.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"
#include "axo/runtime/torque_estimator.hpp"
#include "bindings.hpp"
#include "json_bridge.hpp"
#include "numpy_arrays.hpp"

namespace axo::python {

namespace {

py::array_t<double> friction_current(const InputArray& omega, double beta, double gamma,
                                     double sigma) {
  std::vector<double> w = to_vector(omega, "omega_motor_rad_s");
  const models::FrictionCurrent<double> f{beta, gamma, sigma};
  for (double& v : w) v = models::friction_current_A(f, v);
  return to_numpy(std::move(w));
}

py::array_t<double> friction_torque(const InputArray& omega, double b, double tau_c, double sigma) {
  std::vector<double> w = to_vector(omega, "omega_motor_rad_s");
  const models::MotorFriction<double> f{b, tau_c, sigma};
  for (double& v : w) v = models::friction_torque_motor_side_Nm(f, v);
  return to_numpy(std::move(w));
}

/// A joint-motor pack, or its `parameters` block alone (the pack's field names).
models::JointMotorParameters joint_from_pack(const py::dict& pack) {
  const nlohmann::json j = from_python(pack);
  return models::joint_parameters_from_json(j.contains("parameters") ? j.at("parameters") : j);
}

/// The simulators' shared options from their Python arguments (joint and arm options alike).
template <class Options>
void set_simulation_options(Options& options, const std::string& hold,
                            const std::string& integrator, double rtol, double atol) {
  if (hold != "zoh" && hold != "foh")
    throw py::value_error("hold: '" + hold + "' is not zoh or foh");
  options.hold = hold == "zoh" ? ident::InputHold::zero_order : ident::InputHold::first_order;
  options.integrator.kind = ident::parse_integrator_kind(integrator);
  options.integrator.relative_tolerance = rtol;
  options.integrator.absolute_tolerance = atol;
}

py::dict simulate_joint(const py::dict& pack, const InputArray& time_s, const InputArray& current_A,
                        double omega0, double angle0, const std::string& hold,
                        const std::string& integrator, double rtol, double atol) {
  const auto p = joint_from_pack(pack);
  ident::JointSimulationOptions options;
  set_simulation_options(options, hold, integrator, rtol, atol);
  const auto t = to_vector(time_s, "time_s");
  const auto i = to_vector(current_A, "current_A");
  if (t.size() != i.size()) throw py::value_error("time_s and current_A differ in length");
  ident::JointTrajectory tr;
  {
    py::gil_scoped_release release;
    tr = ident::simulate_joint(p.motor, t, i, omega0, angle0, options);
  }
  py::dict d;
  d["omega_motor_rad_s"] = to_numpy(std::move(tr.omega_motor_rad_s));
  d["omega_filtered_rad_s"] = to_numpy(std::move(tr.omega_filtered_rad_s));
  d["angle_joint_rad"] = to_numpy(std::move(tr.angle_joint_rad));
  return d;
}

runtime::ConfigPtr arm_config(const py::dict& pack) {
  return runtime::load_arm_pack(from_python(pack), "pack given from Python",
                                runtime::offline_study());
}

py::dict simulate_arm(const py::dict& pack, const InputArray& time_s,
                      const py::array_t<double, py::array::c_style | py::array::forcecast>& current,
                      std::array<double, 2> theta0, std::array<double, 2> dtheta0,
                      const std::string& hold, const std::string& integrator, double rtol,
                      double atol) {
  const auto cfg = arm_config(pack);
  ident::ArmSimulationOptions options;
  set_simulation_options(options, hold, integrator, rtol, atol);
  const auto t = to_vector(time_s, "time_s");
  if (current.ndim() != 2 || current.shape(1) != 2 ||
      static_cast<std::size_t>(current.shape(0)) != t.size())
    throw py::value_error("current_A: expected an (N, 2) array, N = len(time_s)");
  std::vector<std::array<double, 2>> i(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) i[k] = {current.at(k, 0), current.at(k, 1)};
  ident::ArmTrajectory tr;
  {
    py::gil_scoped_release release;
    tr = ident::simulate_arm(cfg->model, t, i, {theta0, dtheta0}, options);
  }
  std::vector<std::array<double, 2>> theta(tr.state.size()), dtheta(tr.state.size());
  for (std::size_t k = 0; k < tr.state.size(); ++k) {
    theta[k] = tr.state[k].theta_rad;
    dtheta[k] = tr.state[k].dtheta_rad_s;
  }
  py::dict d;
  d["time_s"] = to_numpy(std::move(tr.time_s));
  d["theta_rad"] = to_numpy(std::move(theta));
  d["dtheta_rad_s"] = to_numpy(std::move(dtheta));
  return d;
}

py::array_t<double> emg_envelope(const InputArray& raw, double sample_rate_Hz) {
  std::vector<double> x = to_vector(raw, "raw");
  models::EmgEnvelope env(sample_rate_Hz);
  for (double& v : x) v = env.step(v);
  return to_numpy(std::move(x));
}

runtime::MuscleConfigPtr muscle_config(const py::dict& pack) {
  return runtime::load_muscle_pack(from_python(pack), "pack given from Python",
                                   runtime::offline_study());
}

/// The elbow torque of the pack's muscles for psi (N, M) at the angles (N each) [deg].
py::array_t<double> muscle_torque(
    const py::dict& pack, const py::array_t<double, py::array::c_style | py::array::forcecast>& psi,
    const InputArray& elbow_deg, const InputArray& shoulder_deg) {
  const auto cfg = muscle_config(pack);
  std::vector<models::MuscleSpec> specs;
  for (const auto& c : cfg->muscles) specs.push_back(c.spec);
  models::MuscleTorqueModel model(specs, cfg->geometry, 1.0 / cfg->torque_rate_Hz);
  const auto e = to_vector(elbow_deg, "elbow_deg");
  const auto s = to_vector(shoulder_deg, "shoulder_deg");
  if (psi.ndim() != 2 || static_cast<std::size_t>(psi.shape(1)) != specs.size() ||
      static_cast<std::size_t>(psi.shape(0)) != e.size() || s.size() != e.size())
    throw py::value_error("psi: expected an (N, muscles) array with N angles of each joint");
  std::vector<double> tau(e.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    std::array<double, models::kMaxMuscles> p{};
    for (std::size_t m = 0; m < specs.size(); ++m) p[m] = psi.at(k, m);
    tau[k] = model.step(p, e[k], s[k]);
  }
  return to_numpy(std::move(tau));
}

runtime::ControlMode parse_mode(const std::string& m) {
  if (m == "position") return runtime::ControlMode::position;
  if (m == "admittance") return runtime::ControlMode::admittance;
  if (m == "torque") return runtime::ControlMode::torque;
  throw py::value_error("mode: '" + m + "' is not one of position, admittance, torque");
}

const char* fault_name(runtime::Fault f) {
  switch (f) {
    case runtime::Fault::none:
      return "none";
    case runtime::Fault::non_finite_sensor:
      return "non_finite_sensor";
    case runtime::Fault::sensor_out_of_range:
      return "sensor_out_of_range";
  }
  return "unknown";
}

}  // namespace

void bind_models(py::module_& m) {
  m.def("friction_current", &friction_current, py::arg("omega_motor_rad_s"),
        py::arg("beta_A_s_per_rad"), py::arg("gamma_A"), py::arg("sigma_s_per_rad"));
  m.def("friction_torque", &friction_torque, py::arg("omega_motor_rad_s"),
        py::arg("viscous_Nm_s_per_rad"), py::arg("coulomb_Nm"), py::arg("sigma_s_per_rad"));
  m.def("simulate_joint", &simulate_joint, py::arg("pack"), py::arg("time_s"), py::arg("current_A"),
        py::arg("omega0_rad_s") = 0.0, py::arg("angle0_rad") = 0.0, py::arg("hold") = "foh",
        py::arg("integrator") = "cvodes", py::arg("rtol") = 1e-9, py::arg("atol") = 1e-10);
  m.def("simulate_arm", &simulate_arm, py::arg("pack"), py::arg("time_s"), py::arg("current_A"),
        py::arg("theta0_rad") = std::array<double, 2>{0.0, 0.0},
        py::arg("dtheta0_rad_s") = std::array<double, 2>{0.0, 0.0}, py::arg("hold") = "foh",
        py::arg("integrator") = "cvodes", py::arg("rtol") = 1e-9, py::arg("atol") = 1e-10);
  m.def("emg_envelope", &emg_envelope, py::arg("raw"), py::arg("sample_rate_Hz"));
  m.def("muscle_torque", &muscle_torque, py::arg("pack"), py::arg("psi"), py::arg("elbow_deg"),
        py::arg("shoulder_deg"));

  py::class_<runtime::TorqueEstimator>(m, "TorqueEstimator")
      .def(py::init([](const py::dict& pack) {
             return std::make_unique<runtime::TorqueEstimator>(muscle_config(pack));
           }),
           py::arg("pack"))
      .def("push_emg", &runtime::TorqueEstimator::push_emg, py::arg("band"), py::arg("t_s"),
           py::arg("pods"))
      .def("grid_step", &runtime::TorqueEstimator::grid_step, py::arg("t_s"), py::arg("elbow_deg"),
           py::arg("shoulder_deg"))
      .def("psi", &runtime::TorqueEstimator::psi, py::arg("muscle"))
      .def_property_readonly("raw_torque_Nm", &runtime::TorqueEstimator::raw_torque_Nm)
      .def_property_readonly("stale", &runtime::TorqueEstimator::stale);

  py::class_<runtime::ComputedTorqueController>(m, "ComputedTorqueController")
      .def(py::init([](const py::dict& pack, double tick_s) {
             return std::make_unique<runtime::ComputedTorqueController>(arm_config(pack), tick_s);
           }),
           py::arg("pack"), py::arg("tick_s") = 0.005)
      .def(
          "tick",
          [](runtime::ComputedTorqueController& c, std::array<double, 2> theta,
             std::array<double, 2> dtheta, std::array<double, 2> theta_ref,
             std::array<double, 2> dtheta_ref, std::array<double, 2> ddtheta_ref,
             const std::string& mode, double human_torque, bool enable, bool emergency_stop,
             bool reset_fault) {
            runtime::ControllerInput in;
            in.mode = parse_mode(mode);
            in.human_torque_Nm = human_torque;
            in.theta_rad = theta;
            in.dtheta_rad_s = dtheta;
            in.theta_ref_rad = theta_ref;
            in.dtheta_ref_rad_s = dtheta_ref;
            in.ddtheta_ref_rad_s2 = ddtheta_ref;
            in.enable = enable;
            in.emergency_stop = emergency_stop;
            in.reset_fault = reset_fault;
            const runtime::ControllerOutput out = c.tick(in);
            py::dict d;
            d["current_A"] = out.current_A;
            d["driver_enabled"] = out.driver_enabled;
            d["saturated"] = out.saturated;
            d["emergency_stopped"] = out.emergency_stopped;
            d["fault"] = fault_name(out.fault);
            return d;
          },
          py::arg("theta_rad"), py::arg("dtheta_rad_s"), py::arg("theta_ref_rad"),
          py::arg("dtheta_ref_rad_s") = std::array<double, 2>{0.0, 0.0},
          py::arg("ddtheta_ref_rad_s2") = std::array<double, 2>{0.0, 0.0},
          py::arg("mode") = "position", py::arg("human_torque_Nm") = 0.0, py::arg("enable") = true,
          py::arg("emergency_stop") = false, py::arg("reset_fault") = false)
      .def_property_readonly("tick_s", &runtime::ComputedTorqueController::tick_s)
      .def_property_readonly("admittance_velocity_rad_s",
                             &runtime::ComputedTorqueController::admittance_velocity_rad_s);
}

}  // namespace axo::python
