// ForceSensorPort of the ATI Net CAN OEM F/T board (drivers/ati).
#pragma once

#include "drivers/ati/ft_sensor_master.hpp"
#include "hil/controller/force_sensor_port.hpp"

namespace hil::controller {

class AtiForceSensorPort final : public ForceSensorPort {
 public:
  /// Throws ati::AtiConfigError for a bad base. The bus must outlive this.
  AtiForceSensorPort(can::CanBus& bus, const ati::FtSensorMasterConfig& config);

  void start() override { master_.start(); }
  std::string identity() const override;
  bool request() noexcept override { return master_.request(); }
  bool handle(const can::CanFrame& frame) noexcept override { return master_.handle(frame); }
  std::optional<ForceSample> poll() noexcept override;
  void missing() noexcept override { master_.missing(); }
  void tare(int n_samples) noexcept override { master_.tare_average(n_samples); }
  std::string describe() const override;
  bool answers_every_sync() const noexcept override { return master_.config().streaming; }
  std::string describe_last_sample() const override { return last_.describe(); }

  const ati::FtSensorMaster& master() const noexcept { return master_; }

 private:
  ati::FtSensorMaster master_;
  ati::FtSample last_;
};

}  // namespace hil::controller
