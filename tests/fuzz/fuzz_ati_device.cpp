// libFuzzer target: the emulated ATI NETCANOEM board (device side) fed
// arbitrary frames on and off its 16 IDs (requests of every opcode, wrong
// lengths, SYNC in streaming mode). It never throws and never sends an
// invalid frame.
#include "drivers/ati/ft_sensor_device.hpp"
#include "drivers/ati/gauge_model.hpp"
#include "fuzz_bus.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hil;
  fuzz::FrameSource source(data, size, 0x10);  // node bits 0x10: the base 0x01's IDs 0x010..0x01F are function code 0
  fuzz::FuzzBus bus(source);
  ati::FtSensorDeviceConfig c;
  c.streaming = size > 0 && (data[0] & 0x80) != 0;
  ati::FtSensorDevice device(bus, ati::GaugeModel::mini45_like(), c);
  while (auto f = source.next()) device.handle(*f);
  return 0;
}
