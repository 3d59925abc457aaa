// Master side of the ATI Net CAN OEM protocol (used by the controller).
//
// Start-up (ATI manual §10; not in the cycle, throws): read the firmware
// version, set the active calibration and check the echo, read one sample
// and refuse a slot flagged "bad calibration" (status bit 6) or any other
// critical bit, read the six matrix rows, counts per unit, unit codes and
// the serial number.
//
// Cycle (never throws, no clock, no allocation):
//   request()        after SYNC k: sends READ_SG (streaming mode: sends
//                    nothing, only arms the wait for the unasked replies,
//                    and drops the results still queued: the caller has
//                    handled every frame received before it sent SYNC k, so
//                    they answer earlier SYNCs and are not sample k)
//   handle(frame)    feed every received frame; collects opcode 0x0 then 0x1.
//                    After a late reply it resynchronises by itself: a 0x1
//                    with no 0x0 before it is a stale tail (dropped), a new
//                    0x0 supersedes an unfinished one (both counted).
//   poll_result()    the finished sample (or a kMissing/kOutOfOrder event)
//   missing()        the caller's deadline for sample k has passed
//
//   w_SI = K · (sg − bias),  K = diag(u_F/cpf ×3, u_T/cpt ×3) · C
//   sg = [sg0..sg5] reordered from the wire order sg0, sg2, sg4 | sg1, sg3, sg5,
//   C the board's active matrix, cpf/cpt counts per force/torque, u_F/u_T
//   the SI value of the board's force/torque unit. The bias (tare) is the
//   host's: the board never subtracts one.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "drivers/ati/gauge_model.hpp"
#include "drivers/ati/protocol.hpp"
#include "drivers/ati/wrench.hpp"
#include "drivers/can/can_bus.hpp"

namespace hil::ati {

enum class SampleStatus : std::uint8_t {
  kOk,           ///< wrench valid, status word 0
  kWarning,      ///< wrench valid; a non-critical status bit is set (watchdog reset, config invalid, CAN bus error)
  kSaturated,    ///< a gauge at the rail (|sg| >= 32767): wrench not trustworthy
  kSensorFault,  ///< a critical status bit is set: stop operation (the board keeps sending)
  kMissing,      ///< no complete reply before the caller's deadline (missing() called)
  kOutOfOrder,   ///< streaming only: a first half (0x0) came while waiting for 0x1, so that SYNC's sample is lost
};

/// "ok", "warning", "saturated", "sensor fault", "missing", "out of order".
const char* to_string(SampleStatus status);

struct FtSample {
  SampleStatus status = SampleStatus::kMissing;
  Wrench wrench{};                ///< sensor frame, N and N·m, bias removed (zero when no data)
  Gauges gauges{};                ///< raw sg0..sg5, gauge counts
  std::uint16_t status_word = 0;  ///< the board's status word (0 when no data)
  std::uint64_t sequence = 0;     ///< number of request() calls when this result was made

  /// True for kOk and kWarning: the wrench may be used.
  bool usable() const { return status == SampleStatus::kOk || status == SampleStatus::kWarning; }
  /// "sensor fault: bit 11 sensor temperature too high (critical), bit 15
  /// any error". Allocates: for logs, not the tight loop.
  std::string describe() const;
};

struct FtSensorMasterConfig {
  std::uint8_t base = kCellBase;                 ///< 7-bit base identifier
  std::uint8_t calibration_index = 0;            ///< slot 0..15 to activate at start-up
  bool streaming = false;                        ///< our SYNC-streaming extension: send no requests
  std::chrono::microseconds reply_timeout{100'000};  ///< start-up: wait per request attempt
  int attempts = 3;                              ///< start-up: tries per request
};

/// What start() read from the board.
struct SensorInfo {
  FirmwareVersion firmware;
  std::uint8_t calibration_index = 0;
  Matrix6f calibration = Matrix6f::Zero();  ///< C as sent (rows Fx..Tz, columns SG0..SG5)
  CountsPerUnit counts;
  UnitCodes units;
  std::string serial;
  Matrix6d si_matrix = Matrix6d::Zero();    ///< K: SI per gauge count
  std::uint16_t startup_status = 0;         ///< status word of the start-up sample
};

struct FtSensorMasterCounters {
  std::uint64_t requests = 0;        ///< request() calls
  std::uint64_t samples = 0;         ///< complete samples (any status from the board)
  std::uint64_t missing = 0;
  std::uint64_t out_of_order = 0;    ///< 0x1 while waiting for 0x0 (stale, dropped) or 0x0 while waiting for 0x1 (superseded)
  std::uint64_t malformed = 0;       ///< sensor-ID frames with a wrong length
  std::uint64_t unexpected = 0;      ///< well-formed replies nobody waited for (late, duplicate, other opcodes)
  can::SendCounters request_sends;   ///< READ_SG requests sent / failed, last failure's status
  std::uint64_t dropped_results = 0; ///< results overwritten because poll_result() was not called
  std::uint64_t stale_results = 0;   ///< streaming: results of earlier SYNCs still queued at request(), dropped
};

class FtSensorMaster {
 public:
  /// Throws AtiConfigError for a base above 0x7F, a calibration index above
  /// 15 or a non-positive timeout/attempt count. The bus must outlive this.
  FtSensorMaster(can::CanBus& bus, FtSensorMasterConfig config = {});

  /// Start-up sequence (see top of file). Blocks up to about 12 requests ×
  /// attempts × reply_timeout; ignores frames of other IDs meanwhile (give
  /// it the bus before the cyclic exchange starts). Throws AtiStartupError
  /// naming the step and what was received, CanBusError on bus failure.
  /// Not for the cycle. May be called again (re-start) at any time.
  const SensorInfo& start();
  bool started() const { return started_; }
  /// Throws AtiError if start() has not succeeded.
  const SensorInfo& info() const;

  // ---- cyclic: never throw, no allocation --------------------------------
  /// Begin sample k: sends READ_SG (polled) or arms the wait (streaming). A
  /// previous sample still incomplete is reported kMissing first. Returns
  /// false if not started or the send failed (counted).
  bool request();
  /// Feed one received frame. Returns true if it was one of the sensor's
  /// IDs (consumed, even if ignored as malformed/unexpected).
  bool handle(const can::CanFrame& frame);
  /// The oldest finished result, if any (a small fixed queue of 8).
  std::optional<FtSample> poll_result();
  /// The caller's deadline for the current sample has passed: reports it
  /// kMissing and stops waiting. Returns false if nothing was outstanding.
  bool missing();
  /// True while a requested sample is incomplete.
  bool waiting() const { return state_ != State::kIdle; }

  /// Tare now: bias = gauges of the latest usable sample. False if none yet.
  bool tare();
  /// Tare over the next `n_samples` usable samples (their mean becomes the
  /// bias; samples during the average are reported with the old bias).
  void tare_average(int n_samples);
  bool tare_pending() const { return tare_remaining_ > 0; }
  /// Bias in gauge counts (sg0..sg5).
  const Vector6d& bias() const { return bias_; }
  void set_bias(const Vector6d& bias_counts) { bias_ = bias_counts; }

  /// SI wrench for raw gauges with the current bias (K·(sg − bias)).
  Wrench to_wrench(const Gauges& gauges) const;

  const FtSensorMasterCounters& counters() const { return counters_; }
  const FtSensorMasterConfig& config() const { return config_; }

  /// Convenience for tools and tests that own the bus: request(), then
  /// receive until the sample is complete or `timeout` passes (→ kMissing).
  /// Frames of other IDs are dropped. Not for a loop that shares the bus.
  /// Throws CanBusError on bus failure.
  FtSample read_sample(std::chrono::microseconds timeout);

 private:
  enum class State : std::uint8_t { kIdle, kWaitFirst, kWaitSecond };

  void push(const FtSample& s);
  FtSample make_event(SampleStatus status) const;
  void complete(const SgSecondReply& second);
  void transact_expect(const can::CanFrame& request, std::uint8_t first_reply_opcode,
                       int n_replies, std::array<can::CanFrame, 3>& replies, const char* step);

  can::CanBus& bus_;
  FtSensorMasterConfig config_;
  SensorInfo info_;
  bool started_ = false;
  State state_ = State::kIdle;
  SgFirstReply first_{};
  Vector6d bias_ = Vector6d::Zero();
  Vector6d tare_sum_ = Vector6d::Zero();
  int tare_remaining_ = 0;
  int tare_total_ = 0;
  std::optional<Gauges> last_usable_gauges_;
  std::array<FtSample, 8> queue_{};
  std::size_t queue_head_ = 0, queue_size_ = 0;
  FtSensorMasterCounters counters_;
};

}  // namespace hil::ati
