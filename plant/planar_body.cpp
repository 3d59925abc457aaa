#include "plant/planar_body.hpp"

#include <cmath>

#include "plant/plant_error.hpp"

namespace hil::plant {

double wrap_pi(double a) noexcept {
  while (a > kPi) a -= 2.0 * kPi;
  while (a <= -kPi) a += 2.0 * kPi;
  return a;
}

void require_robot(bool ok, const std::string& what) {
  if (!ok) throw PlantError("robot: " + what);
}

void set_planar_mass(dBodyID body, double m_kg, double I_kgm2) {
  dMass mass;
  dMassSetZero(&mass);
  dMassSetParameters(&mass, m_kg, 0.0, 0.0, 0.0, I_kgm2, I_kgm2, I_kgm2, 0.0, 0.0, 0.0);
  dBodySetMass(body, &mass);
}

double body_angle(dBodyID b) noexcept {
  const dReal* R = dBodyGetRotation(b);  // row-major 3x4
  return std::atan2(R[4], R[0]);         // angle of the body x axis in W
}

}  // namespace hil::plant
