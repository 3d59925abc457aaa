// ODE library initialisation (once per process) and RAII for a world.
#pragma once

#include <ode/ode.h>

namespace hil::plant {

/// Initialises ODE once (thread-safe); later calls do nothing. Setup path.
/// Throws PlantError if ODE is not built in double precision.
void ensure_ode_initialised();

/// An ODE world with zero gravity and the contact parameters the plant
/// needs (no surface layer, no correcting-velocity limit). Owns the world
/// and one contact joint group.
class OdeWorld {
 public:
  OdeWorld();
  ~OdeWorld();
  OdeWorld(const OdeWorld&) = delete;
  OdeWorld& operator=(const OdeWorld&) = delete;

  dWorldID world() const noexcept { return world_; }
  dJointGroupID contacts() const noexcept { return contacts_; }

 private:
  dWorldID world_ = nullptr;
  dJointGroupID contacts_ = nullptr;
};

}  // namespace hil::plant
