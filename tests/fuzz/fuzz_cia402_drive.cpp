// libFuzzer target: the emulated CiA 402 drive (device side): its LocalNode
// (SDO server, NMT, PDOs, SYNC, heartbeat consumer, EMCY) and the power
// state machine, fed arbitrary frames at arbitrary times. The drive must
// never throw from handle()/process(), never send an invalid frame, and
// never apply more than its 0x6072 limit.
#include <cmath>
#include <cstdlib>

#include "drivers/cia402/cia402_drive.hpp"
#include "fuzz_bus.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hil;
  fuzz::FrameSource source(data, size, 1);
  fuzz::FuzzBus bus(source);
  cia402::DriveParameters p;
  p.node_id = 1;
  p.can_fd = size > 0 && (data[0] & 0x80) != 0;
  p.load_encoder_increments = (size > 1 && (data[1] & 0x80)) ? 1048576 : 0;
  cia402::Cia402Drive drive(bus, p);
  drive.set_cycle_callback([](cia402::Cia402Drive& d, const canopen::SyncEvent&) {
    d.set_feedback(0.5, -1.0, d.applied_torque_nm());
    d.set_load_feedback(0.005, -0.01);
  });
  drive.start(source.now_us());
  const double limit_nm = 1.0001 * p.rated_torque_mnm * 1e-3 * 32.767;  // INT16 per mille at most
  while (auto f = source.next()) {
    drive.handle(*f, source.now_us());
    drive.process(source.now_us());
    const double tau = drive.applied_torque_nm();
    if (!std::isfinite(tau) || std::abs(tau) > limit_nm) std::abort();
  }
  return 0;
}
