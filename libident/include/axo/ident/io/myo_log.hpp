// Myo armband logs (`docs/reference/formats.md#myo-emg-and-imu-logs`), both stamped by the PC clock
// (s since the epoch):
//
//   time,pod1,...,pod8        <name>_emg<band>.csv   signed 8-bit samples, ~80 Hz irregular
//   time,ax,ay,az,gx,gy,gz    <name>_imu<band>.csv   accelerometer in g, gyroscope in deg/s, ~50 Hz
//
// EMG stays in raw int8 counts (the EMG chain normalises by 128); IMU is read into SI units.
// EMG times may repeat (two samples of a packet share an arrival time); IMU times must increase.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace axo::ident {

inline constexpr double kStandardGravity_m_s2 = 9.80665;  ///< the IMU's "g"

/// The headers of the two logs, for the readers and the writers.
inline constexpr std::array<const char*, 9> kMyoEmgColumns{"time", "pod1", "pod2", "pod3", "pod4",
                                                           "pod5", "pod6", "pod7", "pod8"};
inline constexpr std::array<const char*, 7> kMyoImuColumns{"time", "ax", "ay", "az",
                                                           "gx",   "gy", "gz"};

struct MyoEmgLog {
  std::string path;
  std::vector<long> line;
  std::vector<double> time_s;
  std::vector<std::array<int, 8>> pod;  ///< [sample][pod 1..8 at index 0..7], -128..127
  std::size_t size() const { return time_s.size(); }
};

struct MyoImuLog {
  std::string path;
  std::vector<long> line;
  std::vector<double> time_s;
  std::vector<std::array<double, 3>> accel_m_s2;
  std::vector<std::array<double, 3>> gyro_rad_s;
  std::size_t size() const { return time_s.size(); }
};

MyoEmgLog read_myo_emg(const std::string& path);
MyoImuLog read_myo_imu(const std::string& path);

/// An EMG log's text: times to the microsecond, the int8 samples as integers.
std::string myo_emg_text(const std::vector<double>& time_s,
                         const std::vector<std::array<int, 8>>& pods);

/// An IMU log's rows in file units (g, deg/s).
struct MyoImuRows {
  std::vector<double> time_s;
  std::vector<std::array<double, 3>> accel_g, gyro_deg_s;
};

/// An IMU log's text: times to the microsecond, accelerations to 1e-4 g, rates to 0.01 deg/s.
std::string myo_imu_text(const MyoImuRows& rows);

}  // namespace axo::ident
