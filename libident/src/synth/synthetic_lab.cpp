#include "axo/ident/synth/synthetic_lab.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/sim/cvodes_integrator.hpp"
#include "axo/models/driver_velocity_filter.hpp"

namespace axo::ident {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// The command of row k: row 0 disabled (the idle sample), then the signal from t_1 on.
DriverCommand command(ExcitationSignal& s, const CurrentCommandMapping& m,
                      const std::vector<long>& t_ms, std::size_t k, double angle_deg) {
  if (k == 0) return DriverCommand{};
  return encode_current_reference(
      s.current_A(1e-3 * static_cast<double>(t_ms[k] - t_ms[1]), angle_deg), m);
}

/// The unconnected channel: angle pinned near 204 deg (ADC 0-2), velocity and current floating
/// between ADC 0 and about mid-scale.
MotorLogRows unconnected_channel(const MeasurementModel& meas, const std::vector<long>& t_ms,
                                 RandomStream& rng) {
  MotorLogRows r;
  double u = 0.5;
  for (std::size_t k = 0; k + 1 < t_ms.size(); ++k) {
    u = std::clamp(0.98 * u + 0.01 + 0.08 * rng.normal(), 0.0, 1.0);
    const double code = std::round(380.0 * u);
    r.time_ms.push_back(t_ms[k]);
    r.angle.push_back(
        micro(204.0 - meas.angle_step_deg * std::round(std::abs(rng.normal()) * 0.4)));
    r.velocity_rad_s.push_back(micro((code - 511.5) * meas.velocity_step_rad_s));
    r.current_A.push_back(
        micro(std::round((-7.5 + 4.5 * u) / meas.current_step_A) * meas.current_step_A));
  }
  return r;
}

}  // namespace

SyntheticTest simulate_bench_test(const models::JointMotor<double>& truth,
                                  const BenchTestSpec& spec, const MeasurementModel& meas,
                                  std::uint64_t seed) {
  if (!spec.command) throw std::invalid_argument("simulate_bench_test: no command signal");
  RandomStream clock_rng(derive_seed(seed, "clock")), noise_rng(derive_seed(seed, "noise")),
      dead_rng(derive_seed(seed, "motor2"));
  const std::size_t rows = static_cast<std::size_t>(std::llround(spec.duration_s * 100.0)) - 1;
  const std::vector<long> t_ms = logger_clock_ms(meas, rows, 300, clock_rng);

  const double tau_f = models::driver_velocity_filter_time_constant_s();
  const double N = truth.gear_ratio;
  double i_ref = 0.0;
  // State: driver current, motor speed, filtered speed, motor angle.
  auto rhs = [&](double, const double* x, double* dx) {
    dx[0] = (i_ref - x[0]) / meas.driver_current_lag_s;
    dx[1] = models::joint_acceleration_motor_side(truth, meas.current_lag_in_monitor ? i_ref : x[0],
                                                  x[1]);
    dx[2] = models::driver_velocity_filter_derivative(x[2], x[1], tau_f);
    dx[3] = x[1];
  };
  IntegratorOptions opt;
  opt.relative_tolerance = 1e-9;
  opt.absolute_tolerance = 1e-10;
  CvodesIntegrator ode(4, rhs, opt);
  double x[4] = {0.0, 0.0, 0.0, 0.0};

  SyntheticTest out;
  out.name = spec.name;
  out.description = spec.command->describe();
  MotorLogRows m1;
  std::vector<std::array<DriverCommand, 2>> input;
  double amin = INFINITY, amax = -INFINITY;
  for (std::size_t k = 0; k < rows; ++k) {
    if (k > 0) {
      ode.reset(1e-3 * static_cast<double>(t_ms[k - 1]), x);  // the command jumps at each row
      ode.advance(1e-3 * static_cast<double>(t_ms[k]), x);
    }
    const double angle_deg = spec.initial_angle_deg + kRadToDeg * x[3] / N;
    amin = std::min(amin, angle_deg);
    amax = std::max(amax, angle_deg);
    m1.time_ms.push_back(t_ms[k]);
    m1.angle.push_back(measure_angle_deg(meas, angle_deg, noise_rng));
    m1.velocity_rad_s.push_back(measure_velocity_rad_s(meas, x[2], noise_rng));
    m1.current_A.push_back(measure_current_A(meas, x[0], noise_rng));
    DriverCommand off;
    off.pwm = 1.0;
    const DriverCommand cmd = command(*spec.command, spec.mapping, t_ms, k, angle_deg);
    input.push_back({cmd, off});
    i_ref = current_reference_A(cmd, spec.mapping);
  }
  out.angle_min_deg[0] = amin;
  out.angle_max_deg[0] = amax;
  out.angle_min_deg[1] = out.angle_max_deg[1] = 204.0;
  out.motor1_log = motor_log_text(m1);
  out.motor2_log = motor_log_text(unconnected_channel(meas, t_ms, dead_rng));
  out.input_log = input_log_text(input);
  return out;
}

SyntheticTest simulate_arm_test(const models::ArmModel<double>& truth, const ArmTestSpec& spec,
                                const MeasurementModel& meas, std::uint64_t seed) {
  if (!spec.shoulder_command || !spec.elbow_command)
    throw std::invalid_argument("simulate_arm_test: a command signal is missing");
  RandomStream clock_rng(derive_seed(seed, "clock")), noise_rng(derive_seed(seed, "noise"));
  const std::size_t rows = static_cast<std::size_t>(std::llround(spec.duration_s * 100.0)) - 1;
  const std::vector<long> t_ms = logger_clock_ms(meas, rows, 300, clock_rng);

  const double tau_f = models::driver_velocity_filter_time_constant_s();
  std::array<double, 2> i_ref{0.0, 0.0};
  using models::Vec2;
  // State: currents (2), angles (2), joint speeds (2), filtered motor speeds (2); index 0 shoulder.
  auto rhs = [&](double, const double* x, double* dx) {
    const Vec2<double> i =
        meas.current_lag_in_monitor ? Vec2<double>(i_ref[0], i_ref[1]) : Vec2<double>(x[0], x[1]);
    const Vec2<double> a =
        models::arm_acceleration(truth, Vec2<double>(x[2], x[3]), Vec2<double>(x[4], x[5]), i);
    for (int j = 0; j < 2; ++j) {
      dx[j] = (i_ref[j] - x[j]) / meas.driver_current_lag_s;
      dx[2 + j] = x[4 + j];
      dx[4 + j] = a(j);
      dx[6 + j] = models::driver_velocity_filter_derivative(
          x[6 + j], truth.joints[j].gear_ratio * x[4 + j], tau_f);
    }
  };
  IntegratorOptions opt;
  opt.relative_tolerance = 1e-9;
  opt.absolute_tolerance = 1e-10;
  CvodesIntegrator ode(8, rhs, opt);
  double x[8] = {
      0, 0, spec.initial_angle_deg[0] / kRadToDeg, spec.initial_angle_deg[1] / kRadToDeg, 0, 0,
      0, 0};
  // Start at rest with the drivers holding nothing: the arm is held by hand until row 1, so the
  // first interval starts from the initial pose at rest.
  SyntheticTest out;
  out.name = spec.name;
  out.description = "shoulder: " + spec.shoulder_command->describe() +
                    "; elbow: " + spec.elbow_command->describe();
  MotorLogRows ch[2];  // [0] motor1 = elbow, [1] motor2 = shoulder
  std::vector<std::array<DriverCommand, 2>> input;
  for (int c = 0; c < 2; ++c) {
    out.angle_min_deg[c] = INFINITY;
    out.angle_max_deg[c] = -INFINITY;
  }
  for (std::size_t k = 0; k < rows; ++k) {
    if (k > 1) {
      ode.reset(1e-3 * static_cast<double>(t_ms[k - 1]), x);
      ode.advance(1e-3 * static_cast<double>(t_ms[k]), x);
    }
    for (int c = 0; c < 2; ++c) {
      const int j = c == 0 ? 1 : 0;  // channel -> joint
      const double angle_deg = kRadToDeg * x[2 + j];
      out.angle_min_deg[c] = std::min(out.angle_min_deg[c], angle_deg);
      out.angle_max_deg[c] = std::max(out.angle_max_deg[c], angle_deg);
      if (c == 1 && k + 1 == rows) continue;  // motor2 has N - 1 rows
      ch[c].time_ms.push_back(t_ms[k]);
      ch[c].angle.push_back(measure_angle_deg(meas, angle_deg, noise_rng));
      ch[c].velocity_rad_s.push_back(measure_velocity_rad_s(meas, x[6 + j], noise_rng));
      ch[c].current_A.push_back(measure_current_A(meas, x[j], noise_rng));
    }
    const DriverCommand cs =
        command(*spec.shoulder_command, spec.shoulder_mapping, t_ms, k, kRadToDeg * x[2]);
    const DriverCommand ce =
        command(*spec.elbow_command, spec.elbow_mapping, t_ms, k, kRadToDeg * x[3]);
    input.push_back({ce, cs});
    i_ref = {current_reference_A(cs, spec.shoulder_mapping),
             current_reference_A(ce, spec.elbow_mapping)};
  }
  out.motor1_log = motor_log_text(ch[0]);
  out.motor2_log = motor_log_text(ch[1]);
  out.input_log = input_log_text(input);
  return out;
}

double default_bench_offset_A(models::JointId joint) {
  return joint == models::JointId::elbow ? 0.4 : 1.0;
}

}  // namespace axo::ident
