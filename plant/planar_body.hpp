// Small ODE helpers shared by the planar robot models (PagillaArm,
// FivebarArm): bodies that move in the W x–y plane about z. Setup or
// cycle-safe as stated.
#pragma once

#include <string>

#include <ode/ode.h>

namespace hil::plant {

inline constexpr double kPi = 3.14159265358979323846;

/// a wrapped to (−π, π] [rad]. Cycle-safe.
double wrap_pi(double a) noexcept;
/// Throws PlantError("robot: " + what) unless ok. Setup path.
void require_robot(bool ok, const std::string& what);
/// Mass m [kg] at the body's origin with inertia I [kg·m²] about every axis
/// (only z moves; Ixx = Iyy = I keeps the tensor valid and removes any
/// gyroscopic coupling). Setup path.
void set_planar_mass(dBodyID body, double m_kg, double I_kgm2);
/// The angle of the body's x axis in W about z [rad], in (−π, π]. Cycle-safe.
double body_angle(dBodyID body) noexcept;

}  // namespace hil::plant
