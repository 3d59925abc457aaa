#include "plant/ode_runtime.hpp"

#include <mutex>

#include "plant/plant_error.hpp"

namespace hil::plant {

void ensure_ode_initialised() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  int precision = 0;
  if (dGetConfiguration() == nullptr || dCheckConfiguration("ODE_double_precision") == 0) {
    (void)precision;
    throw PlantError("ODE is not built in double precision (dCheckConfiguration(\"ODE_double_precision\") = 0)");
  }
}

OdeWorld::OdeWorld() {
  ensure_ode_initialised();
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0.0, 0.0, 0.0);
  dWorldSetERP(world_, 0.2);
  dWorldSetCFM(world_, 1e-10);
  dWorldSetContactSurfaceLayer(world_, 0.0);
  dWorldSetContactMaxCorrectingVel(world_, dInfinity);
  dWorldSetAutoDisableFlag(world_, 0);
  contacts_ = dJointGroupCreate(0);
}

OdeWorld::~OdeWorld() {
  dJointGroupDestroy(contacts_);
  dWorldDestroy(world_);
}

}  // namespace hil::plant
