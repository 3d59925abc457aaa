// SDO server (CiA 301, 7.2.4): requests on 0x600+id, responses on
// 0x580+id, 8-byte frames. Supports expedited upload/download, segmented
// upload (strings such as 0x1008, toggle bit checked) and segmented
// download; block transfer is answered with abort 0x05040001. Accesses go
// through the OD's checked path, so abort codes come from the OD checks and
// from the write hooks.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "drivers/can/can_bus.hpp"
#include "drivers/canopen/common.hpp"
#include "drivers/canopen/object_dictionary.hpp"
#include "drivers/canopen/sdo_abort.hpp"

namespace hil::canopen {

class SdoServer {
 public:
  /// Throws CanopenError on an invalid node ID.
  SdoServer(ObjectDictionary& od, can::CanBus& bus, NodeId node_id);

  /// Processes a frame; returns true if it is addressed to this server
  /// (ID 0x600+id). A request with DLC != 8 is ignored (no response;
  /// counted in bad_frames()). Never throws; may run in the cycle.
  bool handle(const can::CanFrame& frame, std::uint64_t now_us = 0) noexcept;

  /// Aborts a segmented transfer that saw no request for
  /// `segment_timeout_ms` (abort 0x05040000). Never throws.
  void process(std::uint64_t now_us) noexcept;

  void set_segment_timeout_ms(std::uint32_t ms) { segment_timeout_ms_ = ms; }
  /// Drops any transfer in progress (NMT reset). Never throws.
  void reset() noexcept;

  bool transfer_in_progress() const { return mode_ != Mode::kIdle; }
  std::uint32_t bad_frames() const { return bad_frames_; }
  std::uint32_t aborts_sent() const { return aborts_sent_; }
  /// The last abort code this server sent (kOk if none yet).
  SdoAbortCode last_abort() const { return last_abort_; }
  /// Responses (and aborts) sent and failed, with the last failure's status:
  /// a failed response is lost, the client then times out.
  const can::SendCounters& send_counters() const noexcept { return send_counters_; }

 private:
  enum class Mode { kIdle, kUpload, kDownload };
  void respond(const std::uint8_t (&data)[8]) noexcept;
  void abort(std::uint16_t index, std::uint8_t sub, SdoAbortCode code) noexcept;
  void initiate_download(const can::CanFrame& f, std::uint64_t now_us) noexcept;
  void initiate_upload(const can::CanFrame& f, std::uint64_t now_us) noexcept;
  void download_segment(const can::CanFrame& f, std::uint64_t now_us) noexcept;
  void upload_segment(const can::CanFrame& f, std::uint64_t now_us) noexcept;

  ObjectDictionary& od_;
  can::CanBus& bus_;
  NodeId node_id_;
  Mode mode_ = Mode::kIdle;
  std::uint16_t index_ = 0;
  std::uint8_t subindex_ = 0;
  std::uint8_t toggle_ = 0;
  std::vector<std::uint8_t> buffer_;
  std::size_t offset_ = 0;
  std::optional<std::size_t> expected_size_;
  std::uint64_t last_activity_us_ = 0;
  std::uint32_t segment_timeout_ms_ = 1000;
  std::uint32_t bad_frames_ = 0;
  std::uint32_t aborts_sent_ = 0;
  SdoAbortCode last_abort_ = SdoAbortCode::kOk;
  can::SendCounters send_counters_;
};

}  // namespace hil::canopen
