#include "plant/plant_host.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "drivers/canopen/communication_objects.hpp"
#include "plant/plant_error.hpp"

namespace hil::plant {

cia402::DriveParameters drive_parameters(const PlantConfig& c, std::size_t j) {
  const auto& spec = c.devices.list.drives.at(j);
  cia402::DriveParameters p;
  p.node_id = spec.node_id;
  p.device_name = "hil " + spec.product + " " + spec.name + " (emulated)";
  p.rated_torque_mnm = static_cast<std::uint32_t>(std::lround(spec.rated_torque_nm * 1000.0));
  // 0x6072 = the motor's limit in per mille of the rated torque.
  p.max_torque_permille = static_cast<std::uint16_t>(
      std::min(32767L, std::lround(1000.0 * spec.torque_limit_nm / spec.rated_torque_nm)));
  p.encoder_increments = static_cast<std::uint32_t>(std::lround(spec.counts_per_rev));
  // 0x1006 = 0 until a master writes it, as on a real drive: no SYNC
  // supervision is assumed; meanwhile the cell integrates sim.period_s per
  // SYNC (integrate_pending), never the wall-clock time between SYNCs.
  p.communication_cycle_period_us = 0;
  p.producer_heartbeat_ms = 0;  // the master sets 0x1017
  if (spec.has_load_encoder()) p.load_encoder_increments = static_cast<std::uint32_t>(std::lround(spec.load_counts_per_rev));
  p.can_fd = c.devices.list.can_fd;
  return p;
}

PlantHost::PlantHost(can::CanBus& bus, const PlantConfig& config)
    : bus_(bus),
      cell_(config),
      tau_nm_(cell_.joint_count(), 0.0),
      brake_engaged_at_sync_(cell_.joint_count(), false),
      fault_since_sync_us_(cell_.joint_count(), std::numeric_limits<std::uint64_t>::max()) {
  for (std::size_t j = 0; j < cell_.joint_count(); ++j) {
    brakes_.push_back(config.devices.list.drives[j].holding_brake);
    drives_.push_back(std::make_unique<cia402::Cia402Drive>(bus_, drive_parameters(config, j)));
    drives_[j]->set_cycle_callback([this, j](cia402::Cia402Drive& d, const canopen::SyncEvent&) {
      tau_nm_[j] = d.applied_torque_nm();
      const DriveSample& s = cell_.drive_sample(j);
      d.set_feedback(s.position_rad, s.velocity_rad_s, s.torque_actual_nm);
      const LoadSample& l = cell_.load_sample(j);
      d.set_load_feedback(l.position_rad, l.velocity_rad_s);  // ignored without a load encoder
    });
    drives_[j]->set_fault_callback([this, j, node = drive_parameters(config, j).node_id](std::uint16_t code,
                                                                                         cia402::PowerState) {
      if (stats_.fault_count < PlantHostStats::kMaxFaultEvents)
        stats_.faults[stats_.fault_count] = DriveFaultEvent{j, node, code, cell_.time_s(), supervision_now_us_};
      ++stats_.fault_count;
      fault_since_sync_us_[j] = std::min(fault_since_sync_us_[j], supervision_now_us_);
    });
  }
  start_sensor(config);
}

void PlantHost::start_sensor(const PlantConfig& config) {
  const auto& spec = config.devices.list.sensor;
  if (spec.kind == hil::cell::ForceSensorKind::kCia401AnalogInput) {
    cia401::AnalogInputParameters p;
    p.node_id = spec.node_id;
    p.device_name = "hil CiA 401 analog input (emulated)";
    volts_per_newton_ = config.devices.sensor_volts_per_newton;
    analog_ = std::make_unique<cia401::AnalogInputModule>(bus_, p);
    analog_->set_inputs(analog_inputs_v(cell_.ft_sample()));
    return;
  }
  if (spec.kind != hil::cell::ForceSensorKind::kAtiNetCanOem)
    throw PlantConfigError(std::string("devices.sensor_kind: the plant cannot emulate \"") + hil::cell::to_string(spec.kind) + "\"");
  ati::FtSensorDeviceConfig sc;
  sc.base = spec.base;
  sc.streaming = spec.streaming;
  sensor_streaming_ = sc.streaming;
  request_wait_us_ = static_cast<std::uint64_t>(std::llround(config.sim.sensor_request_wait_s * 1e6));
  sc.noise_counts = 0.0;  // the plant's sensor physics adds the noise (seeded)
  sensor_ = std::make_unique<ati::FtSensorDevice>(bus_, ati::GaugeModel::mini45_like(), sc);
}

cia401::ChannelVolts PlantHost::analog_inputs_v(const FtSample& sample) const noexcept {
  const auto& w = sample.wrench;
  return {w[0] * volts_per_newton_, w[1] * volts_per_newton_, w[2] * volts_per_newton_};
}

void PlantHost::start(std::uint64_t t_us) {
  for (auto& d : drives_) d->start(t_us);
  if (analog_) analog_->start(t_us);
}

void PlantHost::handle(const can::CanFrame& frame, std::uint64_t t_us) {
  const bool is_sync = frame.id == 0x080 && !frame.extended && !frame.rtr && frame.length <= 1;
  supervision_now_us_ = t_us;
  if (is_sync) {
    integrate_pending();  // the previous period, if the owner has not yet
    sync_us_ = t_us;
    seen_sync_ = true;
    periods_since_sync_ = 0;
    std::fill(fault_since_sync_us_.begin(), fault_since_sync_us_.end(), std::numeric_limits<std::uint64_t>::max());
    if (sensor_) {
      const auto& w = cell_.ft_sample().wrench;
      ati::Wrench wrench;
      wrench.force_n = Eigen::Vector3d(w[0], w[1], w[2]);
      wrench.torque_nm = Eigen::Vector3d(w[3], w[4], w[5]);
      sensor_->set_sample(wrench);
    } else {
      analog_->set_inputs(analog_inputs_v(cell_.ft_sample()));
    }
  }
  for (auto& d : drives_) d->handle(frame, t_us);
  if (sensor_) sensor_->handle(frame);
  else analog_->handle(frame, t_us);
  if (is_sync) on_sync();
}

bool PlantHost::awaiting_sensor_request() const noexcept {
  // The CiA 401 module sends its TPDO1 at SYNC: nothing to wait for.
  return pending_ && sensor_ && !sensor_streaming_ && sensor_->counters().requests == sensor_requests_at_sync_;
}

void PlantHost::on_sync() {
  cell_.set_torque_commands(tau_nm_);  // the torques that apply from t_k (docs/design/cycle.md step 1)
  // A drive with a holding brake keeps it engaged outside Operation enabled.
  bool engaged[hil::cell::kMaxDrives] = {};
  for (std::size_t j = 0; j < drives_.size() && j < hil::cell::kMaxDrives; ++j) {
    engaged[j] = brakes_[j] && drives_[j]->state() != cia402::PowerState::kOperationEnabled;
    brake_engaged_at_sync_[j] = engaged[j];
  }
  cell_.set_joint_brakes(std::span<const bool>(engaged, std::min(drives_.size(), hil::cell::kMaxDrives)));
  if (sensor_) sensor_requests_at_sync_ = sensor_->counters().requests;
  pending_ = true;
}

double PlantHost::period_s() const noexcept {
  const double T = static_cast<double>(drives_[0]->od().get<std::uint32_t>(canopen::od::kCommunicationCyclePeriod, 0)) * 1e-6;
  return T > 0.0 ? T : cell_.config().sim.period_s;
}

void PlantHost::integrate_pending() {
  if (!pending_) return;
  pending_ = false;
  const double period = period_s();
  if (cell_.advance_period(period) != AdvanceStatus::kOk) {
    if (stats_.bad_periods++ == 0) stats_.bad_period_s = period;  // the owner reports it
    cell_.advance_period(cell_.config().sim.period_s);
  }
  ++stats_.syncs;
}

bool PlantHost::integrate_if_due(std::uint64_t now_us) {
  if (!pending_ || us_until_due(now_us) > 0) return false;
  integrate_pending();
  return true;
}

std::uint64_t PlantHost::us_until_due(std::uint64_t now_us) const noexcept {
  if (!pending_) return std::numeric_limits<std::uint64_t>::max();
  if (!awaiting_sensor_request()) return 0;
  const std::uint64_t waited = now_us > sync_us_ ? now_us - sync_us_ : 0;
  return waited >= request_wait_us_ ? 0 : request_wait_us_ - waited;
}

bool PlantHost::faulted_since_sync(std::size_t j, std::uint64_t t_us) const noexcept {
  return fault_since_sync_us_[j] <= t_us;
}

bool PlantHost::advance_without_sync(std::uint64_t now_us) {
  integrate_pending();
  if (!seen_sync_) return false;
  const double T = period_s();
  const auto T_us = static_cast<std::uint64_t>(std::llround(T * 1e6));
  const std::uint64_t start_us = sync_us_ + (periods_since_sync_ + 1) * T_us;
  if (start_us > now_us) return false;
  // What each drive applied from start_us: the last SYNC's torque until it
  // faulted, then its own (zero); its brake likewise (docs/safety.md).
  double tau_nm[hil::cell::kMaxDrives] = {};
  bool engaged[hil::cell::kMaxDrives] = {};
  const std::size_t n = std::min(drives_.size(), hil::cell::kMaxDrives);
  for (std::size_t j = 0; j < n; ++j) {
    const bool faulted = faulted_since_sync(j, start_us);
    tau_nm[j] = faulted ? drives_[j]->applied_torque_nm() : tau_nm_[j];
    engaged[j] = faulted ? brakes_[j] && drives_[j]->state() != cia402::PowerState::kOperationEnabled
                         : brake_engaged_at_sync_[j];
  }
  cell_.set_torque_commands(std::span<const double>(tau_nm, n));
  cell_.set_joint_brakes(std::span<const bool>(engaged, n));
  if (cell_.advance_period(T) != AdvanceStatus::kOk) {
    if (stats_.bad_periods++ == 0) stats_.bad_period_s = T;  // the owner reports it
    cell_.advance_period(cell_.config().sim.period_s);
  }
  ++periods_since_sync_;
  ++stats_.periods_without_sync;
  return true;
}

void PlantHost::process(std::uint64_t now_us) {
  supervision_now_us_ = now_us;
  for (auto& d : drives_) d->process(now_us);
  if (analog_) analog_->process(now_us);
}

bool PlantHost::drives_stopped() const {
  for (const auto& d : drives_)
    if (d->nmt_state() != canopen::NmtState::kStopped) return false;
  return true;
}

}  // namespace hil::plant
