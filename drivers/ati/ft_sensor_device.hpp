// Device side of the ATI Net CAN OEM protocol: the emulated board used by
// the plant's sensor and by `ft-emu`. It answers exactly the requests of
// protocol.hpp from a GaugeModel, so a master is exercised the way a real
// board exercises it.
//
// Sampling (docs/design/cycle.md): at each SYNC (COB-ID 0x080) the board takes a sample
// of the wrench its owner last gave to set_sample(); READ_SG requests until
// the next SYNC are answered with that sample. Before the first SYNC each
// READ_SG takes a fresh sample. Streaming mode (OUR EXTENSION, not in the
// ATI manual; off by default) sends the two READ_SG reply frames at every
// SYNC unasked; requests are still answered.
//
//   sg = clamp_i16(round(C⁻¹·(w ⊙ counts/unit)) + offset + noise)
//   noise: N(0, σ²) per gauge and sample, from a seeded mt19937_64
//   (Box–Muller), so a run is reproducible.
//   Saturation (our documented choice; the manual has no overload bit): a
//   gauge outside ±32767 rails at ±32767 and the sample's status has bit 15
//   "any error" set (no critical bit: the real board keeps sending, and
//   the master recognises railed gauges itself).
//
// The owner's order per SYNC k: set_sample(w(t_k)) first, then hand the
// SYNC frame to handle(). Not thread-safe: call every method from one thread.
//
// Malformed frames on the board's IDs (a length that does not fit the
// opcode, an opcode that is no request, an argument out of range) are
// ignored, counted and logged at debug level (the first one at warning);
// they never throw. Frames on other IDs are ignored silently.
#pragma once

#include <chrono>
#include <cstdint>
#include <random>
#include <string>

#include "drivers/ati/gauge_model.hpp"
#include "drivers/ati/protocol.hpp"
#include "drivers/ati/wrench.hpp"
#include "drivers/can/can_bus.hpp"

namespace hil::ati {

struct FtSensorDeviceConfig {
  std::uint8_t base = kCellBase;              ///< 7-bit base identifier
  double noise_counts = 0.0;                  ///< σ of the per-gauge noise, gauge counts
  std::uint64_t seed = 1;                     ///< noise RNG seed
  bool streaming = false;                     ///< send READ_SG replies at each SYNC unasked
  std::string serial = "FTEMU001";            ///< exactly 8 ASCII characters
  FirmwareVersion firmware{3, 8, 12};         ///< >= 3.8: COUNTS_PER_UNIT, UNIT_CODES, DIAG_ADC exist
  std::uint16_t valid_calibration_slots = 0x0001;  ///< bit i set: slot i holds a valid calibration
};

struct FtSensorDeviceCounters {
  std::uint64_t syncs = 0;               ///< SYNC frames seen
  std::uint64_t requests = 0;            ///< well-formed requests handled
  std::uint64_t malformed = 0;           ///< wrong length or argument out of range
  std::uint64_t unknown_opcode = 0;      ///< opcode 0x1, 0x3, 0x4, 0xA, 0xB as a request
  can::SendCounters sends;               ///< replies sent / failed, last failure's status
  std::uint32_t last_rejected_id = 0;    ///< CAN ID of the last malformed/unknown request
  const char* last_reject_reason = "";   ///< why it was ignored (static text)
  std::uint64_t saturated_samples = 0;   ///< samples with a railed gauge
};

class FtSensorDevice {
 public:
  static constexpr std::int16_t kGaugeRail = 32767;

  /// Throws AtiConfigError for a base above 0x7F, a serial that is not 8
  /// characters or a negative noise σ. The bus must outlive the device.
  FtSensorDevice(can::CanBus& bus, GaugeModel model, FtSensorDeviceConfig config = {});

  /// The wrench (sensor frame, N and N·m) the next sample will measure.
  /// Cyclic, allocation-free, never throws.
  void set_sample(const Wrench& wrench_sensor_frame);

  /// Extra status bits to report (fault injection: e.g. temperature too
  /// high); 0 clears. Bit 15 is added automatically when any bit is set.
  void inject_status(std::uint16_t bits) { injected_status_ = bits; }

  /// Handle one received frame (answers requests, samples on SYNC). Cyclic,
  /// never throws, never logs (send failures and ignored frames are counted
  /// in counters()).
  void handle(const can::CanFrame& frame);

  /// Receive one event within `timeout` and handle it; false on timeout.
  /// Throws CanBusError when the interface fails.
  bool poll(std::chrono::microseconds timeout);

  void set_streaming(bool on) { config_.streaming = on; }

  std::uint8_t base() const { return config_.base; }
  std::uint8_t active_calibration() const { return active_calibration_; }
  /// Base / baud divisor code written by SET_BASE / SET_BAUD (effective at
  /// next power-up on a real board; the emulator keeps running unchanged).
  std::optional<std::uint8_t> pending_base() const { return pending_base_; }
  std::optional<std::uint8_t> pending_baud_code() const { return pending_baud_code_; }
  const FtSensorDeviceCounters& counters() const { return counters_; }
  /// The sample READ_SG currently answers with.
  const Gauges& sampled_gauges() const { return sample_gauges_; }
  /// Status word READ_SG currently answers with (injected bits, bit 6 for
  /// an invalid active slot, bit 15 for saturation or any other bit).
  std::uint16_t sampled_status() const;
  const GaugeModel& model() const { return model_; }

 private:
  void take_sample();
  void answer(std::uint8_t opcode, const can::CanFrame& request);
  void send(const can::CanFrame& frame) noexcept;
  void send_sample();
  void reject(const can::CanFrame& frame, const char* why, bool unknown_opcode) noexcept;
  double gaussian();

  can::CanBus& bus_;
  GaugeModel model_;
  FtSensorDeviceConfig config_;
  std::mt19937_64 rng_;
  Wrench wrench_{};
  std::uint16_t injected_status_ = 0;
  std::uint8_t active_calibration_ = 0;
  bool sampled_since_sync_ = false;
  Gauges sample_gauges_{};
  bool sample_saturated_ = false;
  std::optional<std::uint8_t> pending_base_;
  std::optional<std::uint8_t> pending_baud_code_;
  FtSensorDeviceCounters counters_;
};

}  // namespace hil::ati
