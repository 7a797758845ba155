// axo._axo readers: every log format the tools read, as dicts of numpy arrays in SI units (the
// Python layer, axo/readers.py, turns them into typed records). Errors are axo.InputError.
#include "axo/ident/io/controller_log.hpp"
#include "axo/ident/io/input_log.hpp"
#include "axo/ident/io/kincom_export.hpp"
#include "axo/ident/io/motor_log.hpp"
#include "axo/ident/io/myo_log.hpp"
#include "axo/ident/io/session_manifest.hpp"
#include "bindings.hpp"
#include "numpy_arrays.hpp"

namespace axo::python {

namespace {

py::dict motor_log(const std::string& path, const std::string& angle_unit) {
  ident::MotorLog l = ident::read_motor_log(path, ident::parse_angle_unit_choice(angle_unit));
  py::dict d;
  d["path"] = l.path;
  d["line"] = to_numpy(std::move(l.line));
  d["time_s"] = to_numpy(std::move(l.time_s));
  d["angle_joint_rad"] = to_numpy(std::move(l.angle_joint_rad));
  d["velocity_motor_rad_s"] = to_numpy(std::move(l.velocity_motor_rad_s));
  d["current_A"] = to_numpy(std::move(l.current_A));
  d["angle_unit"] = ident::to_string(l.angle_unit);
  d["angle_unit_detected"] = l.angle_unit_detected;
  return d;
}

py::dict kincom_export(const std::string& path) {
  ident::KinComExport k = ident::read_kincom_export(path);
  py::dict d;
  d["path"] = k.path;
  d["subject"] = k.subject;
  d["exercise"] = ident::to_string(k.exercise);
  d["mode"] = k.mode;
  d["speed_rad_s"] = k.speed_deg_s * 3.14159265358979323846 / 180.0;
  d["lever_arm_m"] = k.lever_arm_m;
  d["line"] = to_numpy(std::move(k.line));
  d["angle_rad"] = to_numpy(std::move(k.angle_rad));
  d["velocity_rad_s"] = to_numpy(std::move(k.velocity_rad_s));
  d["force_N"] = to_numpy(std::move(k.force_N));
  d["torque_Nm"] = to_numpy(std::move(k.torque_Nm));
  return d;
}

py::dict myo_emg(const std::string& path) {
  ident::MyoEmgLog e = ident::read_myo_emg(path);
  py::dict d;
  d["path"] = e.path;
  d["line"] = to_numpy(std::move(e.line));
  d["time_s"] = to_numpy(std::move(e.time_s));
  d["pods"] = to_numpy(std::move(e.pod));
  return d;
}

py::dict myo_imu(const std::string& path) {
  ident::MyoImuLog m = ident::read_myo_imu(path);
  py::dict d;
  d["path"] = m.path;
  d["line"] = to_numpy(std::move(m.line));
  d["time_s"] = to_numpy(std::move(m.time_s));
  d["accel_m_s2"] = to_numpy(std::move(m.accel_m_s2));
  d["gyro_rad_s"] = to_numpy(std::move(m.gyro_rad_s));
  return d;
}

py::dict input_log(const std::string& path) {
  const ident::InputLog in = ident::read_input_log(path);
  const std::size_t n = in.command.size();
  std::vector<std::array<double, 2>> pwm(n);
  std::vector<std::array<int, 2>> enabled(n), positive(n);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t c = 0; c < 2; ++c) {
      pwm[k][c] = in.command[k][c].pwm;
      enabled[k][c] = in.command[k][c].enabled;
      positive[k][c] = in.command[k][c].positive;
    }
  py::dict d;
  d["path"] = in.path;
  d["line"] = to_numpy(std::vector<long>(in.line));
  d["pwm"] = to_numpy(std::move(pwm));
  d["enabled"] = to_numpy(std::move(enabled));
  d["positive"] = to_numpy(std::move(positive));
  return d;
}

py::dict controller_log(const std::string& path) {
  ident::ControllerLog c = ident::read_controller_log(path);
  const std::size_t n = c.joint.size();
  std::vector<std::array<double, 2>> theta_ref(n), dtheta_ref(n), theta(n), dtheta(n), pwm(n);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < 2; ++j) {
      theta_ref[k][j] = c.joint[k][j].theta_ref_rad;
      dtheta_ref[k][j] = c.joint[k][j].dtheta_ref_rad_s;
      theta[k][j] = c.joint[k][j].theta_rad;
      dtheta[k][j] = c.joint[k][j].dtheta_rad_s;
      pwm[k][j] = c.joint[k][j].pwm;
    }
  py::dict d;
  d["path"] = c.path;
  d["line"] = to_numpy(std::move(c.line));
  d["time_s"] = to_numpy(std::move(c.time_s));
  d["theta_ref_rad"] = to_numpy(std::move(theta_ref));
  d["dtheta_ref_rad_s"] = to_numpy(std::move(dtheta_ref));
  d["theta_rad"] = to_numpy(std::move(theta));
  d["dtheta_rad_s"] = to_numpy(std::move(dtheta));
  d["pwm"] = to_numpy(std::move(pwm));
  d["events"] = c.events;
  return d;
}

py::dict session_manifest(const std::string& path) {
  const ident::SessionManifest s = ident::read_session_manifest(path);
  py::dict d;
  d["path"] = s.path;
  d["folder"] = s.folder;
  d["subject"] = s.subject;
  d["lever_arm_m"] = s.lever_arm_m;
  d["bands"] = s.bands;
  py::list ex;
  for (const auto& e : s.exercises) {
    py::dict x;
    x["name"] = e.name;
    x["role"] = ident::to_string(e.role);
    x["kincom_path"] = e.kincom_path;
    x["emg_path"] = e.emg_path;
    x["imu_path"] = e.imu_path;
    x["offset_s"] = e.offset_s ? py::object(py::float_(*e.offset_s)) : py::object(py::none());
    ex.append(x);
  }
  d["exercises"] = ex;
  return d;
}

}  // namespace

void bind_readers(py::module_& m) {
  m.def("read_motor_log", &motor_log, py::arg("path"), py::arg("angle_unit") = "detect");
  m.def("read_kincom_export", &kincom_export, py::arg("path"));
  m.def("read_myo_emg", &myo_emg, py::arg("path"));
  m.def("read_myo_imu", &myo_imu, py::arg("path"));
  m.def("read_input_log", &input_log, py::arg("path"));
  m.def("read_controller_log", &controller_log, py::arg("path"));
  m.def("read_session_manifest", &session_manifest, py::arg("path"));
}

}  // namespace axo::python
