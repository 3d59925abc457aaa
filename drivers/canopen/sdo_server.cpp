#include "drivers/canopen/sdo_server.hpp"

#include <algorithm>

namespace hil::canopen {

namespace {
// Command specifiers (CiA 301, 7.2.4.3).
constexpr std::uint8_t kCcsDownloadSegment = 0;
constexpr std::uint8_t kCcsInitiateDownload = 1;
constexpr std::uint8_t kCcsInitiateUpload = 2;
constexpr std::uint8_t kCcsUploadSegment = 3;
constexpr std::uint8_t kCcsAbort = 4;
}  // namespace

SdoServer::SdoServer(ObjectDictionary& od, can::CanBus& bus, NodeId node_id)
    : od_(od), bus_(bus), node_id_(node_id) {
  validate_node_id(node_id, "SDO server node ID");
}

void SdoServer::reset() noexcept {
  mode_ = Mode::kIdle;
  buffer_.clear();
  offset_ = 0;
  toggle_ = 0;
  expected_size_.reset();
}

void SdoServer::respond(const std::uint8_t (&data)[8]) noexcept {
  can::CanFrame frame;  // node ID checked (1..127) in the constructor
  frame.id = cob::sdo_tx(node_id_);
  frame.length = 8;
  std::copy(std::begin(data), std::end(data), frame.data.begin());
  send_counters_.record(bus_.try_send(frame));
}

void SdoServer::abort(std::uint16_t index, std::uint8_t sub, SdoAbortCode code) noexcept {
  std::uint8_t d[8] = {0x80, static_cast<std::uint8_t>(index), static_cast<std::uint8_t>(index >> 8),
                       sub, 0, 0, 0, 0};
  put_le<std::uint32_t>(d + 4, static_cast<std::uint32_t>(code));
  respond(d);
  ++aborts_sent_;
  last_abort_ = code;
  reset();
}

bool SdoServer::handle(const can::CanFrame& f, std::uint64_t now_us) noexcept {
  if (f.id != cob::sdo_rx(node_id_) || f.extended || f.rtr) return false;
  if (f.length != 8) {
    ++bad_frames_;
    return true;
  }
  const std::uint8_t ccs = f.data[0] >> 5;
  switch (ccs) {
    case kCcsInitiateDownload: initiate_download(f, now_us); break;
    case kCcsInitiateUpload: initiate_upload(f, now_us); break;
    case kCcsDownloadSegment: download_segment(f, now_us); break;
    case kCcsUploadSegment: upload_segment(f, now_us); break;
    case kCcsAbort: reset(); break;
    default: {  // block transfers (5, 6) and 7: not supported
      const std::uint16_t index = static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8));
      abort(index, f.data[3], SdoAbortCode::kCommandSpecifier);
      break;
    }
  }
  return true;
}

void SdoServer::initiate_download(const can::CanFrame& f, std::uint64_t now_us) noexcept {
  reset();
  const std::uint16_t index = static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8));
  const std::uint8_t sub = f.data[3];
  const bool expedited = (f.data[0] >> 1) & 1;
  const bool size_indicated = f.data[0] & 1;
  const unsigned n = (f.data[0] >> 2) & 3;
  const OdEntry* e = od_.entry(index, sub);
  if (!e) {
    abort(index, sub, od_.contains(index) ? SdoAbortCode::kSubindexDoesNotExist
                                          : SdoAbortCode::kObjectDoesNotExist);
    return;
  }
  if (!is_writable(e->access)) {
    abort(index, sub, SdoAbortCode::kReadOnly);
    return;
  }
  if (expedited) {
    std::size_t size = 4;
    if (size_indicated) {
      size = 4 - n;
    } else if (size_bytes(e->type) != 0) {
      size = size_bytes(e->type);  // unspecified size: take the type's
    }
    const SdoAbortCode code = od_.write(index, sub, {f.data.data() + 4, size}, WriteOrigin::kSdo);
    if (code != SdoAbortCode::kOk) {
      abort(index, sub, code);
      return;
    }
    const std::uint8_t ok[8] = {0x60, f.data[1], f.data[2], sub, 0, 0, 0, 0};
    respond(ok);
    return;
  }
  // Segmented download.
  if (size_indicated) {
    const std::uint32_t size = get_le<std::uint32_t>(f.data.data() + 4);
    const std::size_t type_size = size_bytes(e->type);
    if ((type_size != 0 && size != type_size) || size > 255) {
      abort(index, sub, SdoAbortCode::kLengthMismatch);
      return;
    }
    expected_size_ = size;
  }
  mode_ = Mode::kDownload;
  index_ = index;
  subindex_ = sub;
  toggle_ = 0;
  last_activity_us_ = now_us;
  const std::uint8_t ok[8] = {0x60, f.data[1], f.data[2], sub, 0, 0, 0, 0};
  respond(ok);
}

void SdoServer::download_segment(const can::CanFrame& f, std::uint64_t now_us) noexcept {
  if (mode_ != Mode::kDownload) {
    abort(index_, subindex_, SdoAbortCode::kCommandSpecifier);
    return;
  }
  const std::uint8_t t = (f.data[0] >> 4) & 1;
  const std::size_t len = 7 - ((f.data[0] >> 1) & 7);
  const bool last = f.data[0] & 1;
  if (t != toggle_) {
    abort(index_, subindex_, SdoAbortCode::kToggleBit);
    return;
  }
  try {  // kept: out of memory answers with abort 0x05040005 (no send wrapped)
    buffer_.insert(buffer_.end(), f.data.begin() + 1, f.data.begin() + 1 + len);
  } catch (...) {
    abort(index_, subindex_, SdoAbortCode::kOutOfMemory);
    return;
  }
  if (buffer_.size() > 255) {
    abort(index_, subindex_, SdoAbortCode::kLengthTooHigh);
    return;
  }
  last_activity_us_ = now_us;
  const std::uint8_t ack[8] = {static_cast<std::uint8_t>(0x20 | (t << 4)), 0, 0, 0, 0, 0, 0, 0};
  if (last) {
    if (expected_size_ && buffer_.size() != *expected_size_) {
      abort(index_, subindex_, SdoAbortCode::kLengthMismatch);
      return;
    }
    const SdoAbortCode code = od_.write(index_, subindex_, buffer_, WriteOrigin::kSdo);
    if (code != SdoAbortCode::kOk) {
      abort(index_, subindex_, code);
      return;
    }
    respond(ack);
    reset();
    return;
  }
  toggle_ ^= 1;
  respond(ack);
}

void SdoServer::initiate_upload(const can::CanFrame& f, std::uint64_t now_us) noexcept {
  reset();
  const std::uint16_t index = static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8));
  const std::uint8_t sub = f.data[3];
  const SdoAbortCode code = od_.check_read(index, sub, WriteOrigin::kSdo);
  if (code != SdoAbortCode::kOk) {
    abort(index, sub, code);
    return;
  }
  const std::span<const std::uint8_t> value = od_.bytes(index, sub);
  if (!value.empty() && value.size() <= 4) {
    std::uint8_t d[8] = {static_cast<std::uint8_t>(0x43 | ((4 - value.size()) << 2)), f.data[1],
                         f.data[2], sub, 0, 0, 0, 0};
    std::copy(value.begin(), value.end(), d + 4);
    respond(d);
    return;
  }
  try {  // kept: out of memory answers with abort 0x05040005 (no send wrapped)
    buffer_.assign(value.begin(), value.end());
  } catch (...) {
    abort(index, sub, SdoAbortCode::kOutOfMemory);
    return;
  }
  mode_ = Mode::kUpload;
  index_ = index;
  subindex_ = sub;
  offset_ = 0;
  toggle_ = 0;
  last_activity_us_ = now_us;
  std::uint8_t d[8] = {0x41, f.data[1], f.data[2], sub, 0, 0, 0, 0};
  put_le<std::uint32_t>(d + 4, static_cast<std::uint32_t>(buffer_.size()));
  respond(d);
}

void SdoServer::upload_segment(const can::CanFrame& f, std::uint64_t now_us) noexcept {
  if (mode_ != Mode::kUpload) {
    abort(index_, subindex_, SdoAbortCode::kCommandSpecifier);
    return;
  }
  const std::uint8_t t = (f.data[0] >> 4) & 1;
  if (t != toggle_) {
    abort(index_, subindex_, SdoAbortCode::kToggleBit);
    return;
  }
  const std::size_t len = std::min<std::size_t>(7, buffer_.size() - offset_);
  const bool last = offset_ + len >= buffer_.size();
  std::uint8_t d[8] = {static_cast<std::uint8_t>((t << 4) | ((7 - len) << 1) | (last ? 1 : 0)),
                       0, 0, 0, 0, 0, 0, 0};
  std::copy(buffer_.begin() + static_cast<std::ptrdiff_t>(offset_),
            buffer_.begin() + static_cast<std::ptrdiff_t>(offset_ + len), d + 1);
  offset_ += len;
  last_activity_us_ = now_us;
  respond(d);
  if (last) {
    reset();
  } else {
    toggle_ ^= 1;
  }
}

void SdoServer::process(std::uint64_t now_us) noexcept {
  if (mode_ == Mode::kIdle || segment_timeout_ms_ == 0) return;
  if (now_us > last_activity_us_ + std::uint64_t{segment_timeout_ms_} * 1000) {
    abort(index_, subindex_, SdoAbortCode::kTimeout);
  }
}

}  // namespace hil::canopen
