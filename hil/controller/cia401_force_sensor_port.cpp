#include "hil/controller/cia401_force_sensor_port.hpp"

#include <chrono>

#include <spdlog/fmt/fmt.h>

#include "drivers/canopen/communication_objects.hpp"
#include "drivers/canopen/nmt.hpp"

namespace hil::controller {

namespace {

std::uint64_t now_us() noexcept {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

hil::cia401::ForceScaling validated(const hil::cia401::ForceScaling& s) {
  s.validate();
  return s;
}

}  // namespace

Cia401ForceSensorPort::Cia401ForceSensorPort(can::CanBus& bus, const hil::cia401::AnalogInputMasterConfig& config,
                                             const hil::cia401::ForceScaling& scaling)
    : bus_(bus), master_(bus, config), scaling_(validated(scaling)) {}

void Cia401ForceSensorPort::start() {
  master_.configure();
  bus_.send(canopen::make_nmt_frame(canopen::NmtCommand::kStart, master_.node_id()));
  armed_ = false;
  late_pending_ = 0;
}

std::string Cia401ForceSensorPort::identity() const {
  const auto& k = scaling_.newton_per_count;
  const auto& o = scaling_.offset_counts;
  return fmt::format("CiA 401 analogue input module node {}: 3-axis force sensor, {:g}/{:g}/{:g} N per count, "
                     "offsets {:g}/{:g}/{:g} counts",
                     master_.node_id(), k[0], k[1], k[2], o[0], o[1], o[2]);
}

std::string Cia401ForceSensorPort::describe() const {
  return fmt::format("TPDO1 of the analogue input module (node {}, COB-ID 0x{:03X})", master_.node_id(),
                     canopen::cob::tpdo(1, master_.node_id()));
}

std::string Cia401ForceSensorPort::describe_last_sample() const {
  if (last_.usable) return "ok";
  return fmt::format("analogue input over range (EMCY 0x3000, channel mask 0x{:02X}; codes {}, {}, {})",
                     last_over_range_mask_, last_codes_[0], last_codes_[1], last_codes_[2]);
}

bool Cia401ForceSensorPort::request() noexcept {
  master_.begin_cycle();
  armed_ = true;
  return true;
}

bool Cia401ForceSensorPort::handle(const can::CanFrame& frame) noexcept {
  const bool tpdo1 = !frame.rtr && !frame.extended && frame.id == canopen::cob::tpdo(1, master_.node_id());
  const bool consumed = master_.handle(frame, now_us());
  // A TPDO1 of a cycle already declared missing came late: not this cycle's.
  if (tpdo1 && late_pending_ > 0 && master_.state().fresh) {
    --late_pending_;
    master_.begin_cycle();
  }
  return consumed;
}

void Cia401ForceSensorPort::missing() noexcept {
  armed_ = false;
  if (late_pending_ < 4) ++late_pending_;  // a lost (not late) frame must not blind the port for long
}

void Cia401ForceSensorPort::tare(int n_samples) noexcept {
  if (n_samples < 1) n_samples = 1;
  tare_sum_n_.setZero();
  tare_total_ = tare_remaining_ = n_samples;
}

std::optional<ForceSample> Cia401ForceSensorPort::poll() noexcept {
  const auto& st = master_.state();
  if (!armed_ || !st.fresh) return std::nullopt;
  armed_ = false;
  const auto f = scaling_.force_n(st.codes);
  const hil::control::Vector3 raw(f[0], f[1], f[2]);
  ForceSample s;
  s.usable = !st.over_range;
  s.status_word = st.over_range ? st.emcy_code : 0;
  s.status = st.over_range ? "over range" : "ok";
  if (s.usable && tare_remaining_ > 0) {
    tare_sum_n_ += raw;
    if (--tare_remaining_ == 0) bias_n_ = tare_sum_n_ / static_cast<double>(tare_total_);
  }
  s.force_S_n = raw - bias_n_;
  s.torque_S_nm.setZero();
  last_ = s;
  last_codes_ = st.codes;
  last_over_range_mask_ = st.over_range_mask;
  return s;
}

}  // namespace hil::controller
