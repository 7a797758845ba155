#include "axo/models/muscle_geometry.hpp"

#include <array>
#include <numbers>

namespace axo::models {

namespace {

struct Table {
  std::array<double, 6> c;  ///< moment-arm polynomial c0..c5 [mm / deg^k]
  double r_s;               ///< shoulder moment arm [mm]
  std::array<double, 6> B;  ///< printed length polynomial B1..B6 [mm / deg^k]
  double shoulder_per_deg;  ///< printed shoulder term [mm / deg]
};

// docs/reference/model.md#the-hill-muscle (Pigeon, Yahia & Feldman 1996).
const std::array<Table, 4> kTables{{
    {{14.660, 4.5322e-1, 1.8047e-3, -2.9883e-5, 0, 0},
     29.21,
     {-25.587e-2, -7.9101e-3, -3.1498e-5, 5.2156e-7, 0, 0},
     -5.0981e-1},
    {{5.5492, 2.3080e-1, 2.3425e-3, -2.0530e-5, 0, 0},
     0.0,
     {-9.6852e-2, -4.0282e-3, -4.0884e-5, 3.5832e-7, 0, 0},
     0.0},
    {{19.490, 1.6681e-1, 10.084e-3, -6.5171e-5, 0, 0},
     0.0,
     {-34.017e-2, -2.9114e-3, -17.60e-5, 11.374e-7, 0, 0},
     0.0},
    {{-23.287, -3.0284e-1, 12.886e-3, -19.092e-5, 13.277e-7, -3.5171e-9},
     -25.40,
     {40.644e-2, 5.2856e-3, -22.491e-5, 33.321e-7, -2.3174e-8, 6.1385e-11},
     4.4331e-1},
}};

}  // namespace

const char* to_string(Muscle m) {
  switch (m) {
    case Muscle::biceps:
      return "biceps";
    case Muscle::brachialis:
      return "brachialis";
    case Muscle::brachioradialis:
      return "brachioradialis";
    case Muscle::triceps:
      return "triceps";
  }
  return "?";
}

Muscle parse_muscle(const std::string& n) {
  for (Muscle m : {Muscle::biceps, Muscle::brachialis, Muscle::brachioradialis, Muscle::triceps})
    if (n == to_string(m)) return m;
  throw std::invalid_argument("muscle '" + n +
                              "': expected biceps, brachialis, brachioradialis or triceps");
}

MuscleGeometry parse_muscle_geometry(const std::string& n) {
  if (n == "excursion") return MuscleGeometry::excursion;
  if (n == "pigeon-table") return MuscleGeometry::pigeon_table;
  throw std::invalid_argument("geometry '" + n + "': expected excursion or pigeon-table");
}

double moment_arm_mm(Muscle m, double th) noexcept {
  const Table& t = kTables[static_cast<int>(m)];
  double r = 0.0, p = 1.0;
  for (double c : t.c) {
    r += c * p;
    p *= th;
  }
  return r;
}

double length_change_mm(Muscle m, double th, double ths, MuscleGeometry g) noexcept {
  const Table& t = kTables[static_cast<int>(m)];
  double s = 0.0, p = th;
  if (g == MuscleGeometry::excursion) {
    for (std::size_t k = 0; k < t.c.size(); ++k) {
      s += t.c[k] * p / static_cast<double>(k + 1);
      p *= th;
    }
    return -(std::numbers::pi / 180.0) * (s + t.r_s * ths);
  }
  for (double B : t.B) {
    s += B * p;
    p *= th;
  }
  return s + t.shoulder_per_deg * ths;
}

}  // namespace axo::models
