// Elbow muscle geometry (`docs/reference/model.md#the-hill-muscle`; Pigeon, Yahia & Feldman 1996).
//
// Moment arm r(theta_e) [mm], a polynomial in the elbow angle in DEGREES, signed (flexors
// positive, triceps negative); two-joint muscles add a constant shoulder moment arm r_s [mm].
// The length change of the muscle-tendon unit from the reference posture (theta_e = theta_s = 0):
// - excursion (default): dl = -(pi/180) [sum_k c_k theta_e^(k+1) / (k+1) + r_s theta_s], the
//   integral of r = -dl/dtheta;
// - pigeon-table: the printed length polynomials (sum_k B_k theta_e^k + s theta_s), which are not
//   consistent with the moment arms; offered to reproduce the thesis.
#pragma once

#include <stdexcept>
#include <string>

namespace axo::models {

enum class Muscle { biceps, brachialis, brachioradialis, triceps };
enum class MuscleGeometry { excursion, pigeon_table };

/// Flexors turn the elbow towards positive angles (flexion); the triceps extends it.
inline constexpr bool is_flexor(Muscle m) { return m != Muscle::triceps; }

const char* to_string(Muscle m);
Muscle parse_muscle(const std::string& name);                   ///< throws std::invalid_argument
MuscleGeometry parse_muscle_geometry(const std::string& name);  ///< "excursion" | "pigeon-table"

/// r(theta_e) [mm] at elbow angle theta_e [deg].
double moment_arm_mm(Muscle m, double elbow_deg) noexcept;

/// Length change from the reference posture [mm].
double length_change_mm(Muscle m, double elbow_deg, double shoulder_deg, MuscleGeometry g) noexcept;

}  // namespace axo::models
