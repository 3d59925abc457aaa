#include "drivers/ati/ft_sensor_device.hpp"

#include <cmath>

#include "drivers/ati/ati_error.hpp"
#include "drivers/ati/status_word.hpp"

namespace hil::ati {
namespace {
// Fixed raw readings for DIAG_ADC indices 0..5 (index 1 is unused on the
// board): plausible mid-scale values of a 12-bit ADC; not modelled further.
constexpr std::uint16_t kDiagAdcValues[6] = {2048, 0, 1650, 2480, 2048, 2046};
}  // namespace

FtSensorDevice::FtSensorDevice(can::CanBus& bus, GaugeModel model, FtSensorDeviceConfig config)
    : bus_(bus), model_(std::move(model)), config_(std::move(config)), rng_(config_.seed) {
  require_valid_base(config_.base);
  if (config_.serial.size() != 8)
    throw AtiConfigError("ATI serial number '" + config_.serial + "' has " +
                         std::to_string(config_.serial.size()) +
                         " characters; it must have exactly 8");
  if (!(config_.noise_counts >= 0.0))
    throw AtiConfigError("ATI gauge noise sigma " + std::to_string(config_.noise_counts) +
                         " counts is negative");
}

void FtSensorDevice::set_sample(const Wrench& w) { wrench_ = w; }

double FtSensorDevice::gaussian() {
  // Box–Muller on two uniforms in (0, 1]; portable across standard libraries.
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * kScale;
  const double u2 = static_cast<double>(rng_() >> 11) * kScale;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

void FtSensorDevice::take_sample() {
  const Vector6d ideal = model_.ideal_gauges(wrench_);
  bool saturated = false;
  for (int i = 0; i < 6; ++i) {
    double v = ideal(i);
    if (config_.noise_counts > 0.0) v += config_.noise_counts * gaussian();
    v = std::round(v);
    if (!(v < kGaugeRail)) {  // also catches NaN
      v = std::isnan(v) ? 0.0 : kGaugeRail;
      saturated = true;
    } else if (v < -kGaugeRail) {
      v = -kGaugeRail;
      saturated = true;
    }
    sample_gauges_[i] = static_cast<std::int16_t>(v);
  }
  sample_saturated_ = saturated;
  if (saturated) ++counters_.saturated_samples;
}

std::uint16_t FtSensorDevice::sampled_status() const {
  std::uint16_t status = injected_status_;
  if (!((config_.valid_calibration_slots >> active_calibration_) & 1u))
    status |= status_bit::kBadCalibration;
  if (sample_saturated_) status |= status_bit::kAnyError;
  if (status != 0) status |= status_bit::kAnyError;
  return status;
}

void FtSensorDevice::send(const can::CanFrame& frame) noexcept {
  counters_.sends.record(bus_.try_send(frame));
}

void FtSensorDevice::send_sample() {
  for (const auto& f : encode_sg_reply(config_.base, sampled_status(), sample_gauges_)) send(f);
}

void FtSensorDevice::reject(const can::CanFrame& frame, const char* why, bool unknown) noexcept {
  ++(unknown ? counters_.unknown_opcode : counters_.malformed);
  counters_.last_rejected_id = frame.id;
  counters_.last_reject_reason = why;
}

void FtSensorDevice::handle(const can::CanFrame& frame) {
  if (!frame.extended && !frame.rtr && !frame.fd && frame.id == kSyncCobId && frame.length <= 1) {
    ++counters_.syncs;
    take_sample();
    sampled_since_sync_ = true;
    if (config_.streaming) send_sample();
    return;
  }
  if (!is_base_frame(frame, config_.base)) return;
  const std::uint8_t op = opcode_of(frame);
  const auto len = request_length(op);
  if (!len) return reject(frame, "opcode is not a request", true);
  if (frame.length != *len) return reject(frame, "wrong length for this request", false);
  answer(op, frame);
}

void FtSensorDevice::answer(std::uint8_t op, const can::CanFrame& req) {
  const std::uint8_t b = config_.base;
  const std::uint8_t arg = req.data[0];
  switch (static_cast<Opcode>(op)) {
    case Opcode::kReadSg:
      if (!sampled_since_sync_) take_sample();
      send_sample();
      break;
    case Opcode::kMatrixRow: {
      if (arg > 5) return reject(req, "matrix row above 5", false);
      std::array<float, 6> row{};
      if ((config_.valid_calibration_slots >> active_calibration_) & 1u)
        for (int j = 0; j < 6; ++j) row[j] = model_.calibration()(arg, j);
      for (const auto& f : encode_matrix_row_reply(b, row)) send(f);
      break;
    }
    case Opcode::kSerial: send(encode_serial_reply(b, config_.serial)); break;
    case Opcode::kSetActiveCal:
      if (arg > 15) return reject(req, "calibration index above 15", false);
      active_calibration_ = arg;  // status bit 6 follows the slot at once
      send(encode_set_active_cal_reply(b, arg));
      break;
    case Opcode::kCountsPerUnit:
      if (!config_.firmware.at_least(3, 7)) return reject(req, "COUNTS_PER_UNIT needs firmware >= 3.7", true);
      send(encode_counts_reply(b, model_.counts()));
      break;
    case Opcode::kUnitCodes:
      if (!config_.firmware.at_least(3, 7)) return reject(req, "UNIT_CODES needs firmware >= 3.7", true);
      send(encode_unit_codes_reply(b, model_.units()));
      break;
    case Opcode::kDiagAdc:
      if (!config_.firmware.at_least(3, 8)) return reject(req, "DIAG_ADC needs firmware >= 3.8", true);
      if (arg > 5) return reject(req, "diagnostic index above 5", false);
      send(encode_diag_adc_reply(b, kDiagAdcValues[arg]));
      break;
    case Opcode::kReset:
      active_calibration_ = 0;
      sampled_since_sync_ = false;
      break;
    case Opcode::kSetBase:
      if (arg > kMaxBase) return reject(req, "base above 0x7F", false);
      pending_base_ = arg;
      send(encode_empty_reply(b, Opcode::kSetBase));
      break;
    case Opcode::kSetBaud:
      pending_baud_code_ = arg;
      send(encode_empty_reply(b, Opcode::kSetBaud));
      break;
    case Opcode::kFirmware: send(encode_firmware_reply(b, config_.firmware)); break;
    default: return reject(req, "opcode is not a request", true);
  }
  ++counters_.requests;
}

bool FtSensorDevice::poll(std::chrono::microseconds timeout) {
  auto event = bus_.receive(timeout);
  if (!event) return false;
  if (const auto* rx = std::get_if<can::ReceivedFrame>(&*event)) handle(rx->frame);
  return true;
}

}  // namespace hil::ati
