#include "drivers/canopen/pdo_mapping.hpp"

namespace hil::canopen {

std::size_t total_bits(std::span<const PdoMapEntry> mapping) noexcept {
  std::size_t n = 0;
  for (const auto& e : mapping) n += e.bits;
  return n;
}

std::size_t payload_bytes(std::span<const PdoMapEntry> mapping) noexcept {
  return (total_bits(mapping) + 7) / 8;
}

void copy_bits(std::uint8_t* dst, std::size_t dst_bit, const std::uint8_t* src, std::size_t src_bit,
               std::size_t n_bits) noexcept {
  if (dst_bit % 8 == 0 && src_bit % 8 == 0 && n_bits % 8 == 0) {
    for (std::size_t i = 0; i < n_bits / 8; ++i) dst[dst_bit / 8 + i] = src[src_bit / 8 + i];
    return;
  }
  for (std::size_t i = 0; i < n_bits; ++i) {
    const std::size_t s = src_bit + i, d = dst_bit + i;
    const bool bit = (src[s / 8] >> (s % 8)) & 1;
    if (bit) {
      dst[d / 8] = static_cast<std::uint8_t>(dst[d / 8] | (1u << (d % 8)));
    } else {
      dst[d / 8] = static_cast<std::uint8_t>(dst[d / 8] & ~(1u << (d % 8)));
    }
  }
}

std::size_t PdoFrameFormat::frame_length(std::size_t mapped_bytes) const noexcept {
  if (!fd) return mapped_bytes;
  for (std::size_t n = mapped_bytes; n < can::kMaxFdLength; ++n)
    if (can::is_valid_fd_length(n)) return n;
  return can::kMaxFdLength;
}

can::CanFrame make_pdo_frame(std::uint32_t cob_id, std::span<const std::uint8_t> mapped,
                             const PdoFrameFormat& format) noexcept {
  can::CanFrame f;  // data zero-initialised: the FD padding
  f.id = cob_id;
  f.fd = format.fd;
  f.bitrate_switch = format.fd && format.bitrate_switch;
  const std::size_t n = std::min(mapped.size(), f.data.size());
  std::copy(mapped.begin(), mapped.begin() + static_cast<std::ptrdiff_t>(n), f.data.begin());
  f.length = static_cast<std::uint8_t>(format.frame_length(mapped.size()));
  return f;
}

PdoPayload::PdoPayload(PdoMapping mapping, PdoFrameFormat format)
    : mapping_(std::move(mapping)), format_(format) {
  const std::size_t bits = total_bits(mapping_);
  if (bits > format_.max_bits()) {
    throw CanopenError(format_.fd ? "PDO mapping of " + std::to_string(bits) +
                                        " bits does not fit a CAN FD frame (at most 512 bits, 64 bytes)"
                                  : "PDO mapping of " + std::to_string(bits) +
                                        " bits does not fit a CAN frame (at most 64)");
  }
  std::size_t off = 0;
  for (const auto& e : mapping_) {
    if (e.bits == 0) {
      throw CanopenError("PDO mapping entry " + format_address(e.index, e.subindex) +
                         " has length 0 bits");
    }
    if (e.bits > 64) {  // reachable on CAN FD only: no mappable object is longer
      throw CanopenError("PDO mapping entry " + format_address(e.index, e.subindex) + " has " +
                         std::to_string(e.bits) + " bits; one object maps at most 64");
    }
    offsets_.push_back(off);
    off += e.bits;
  }
  size_bytes_ = (off + 7) / 8;
}

bool PdoPayload::contains(std::uint16_t index, std::uint8_t subindex) const noexcept {
  for (const auto& e : mapping_) {
    if (e.index == index && e.subindex == subindex) return true;
  }
  return false;
}

std::size_t PdoPayload::position_of(std::uint16_t index, std::uint8_t subindex) const {
  for (std::size_t i = 0; i < mapping_.size(); ++i) {
    if (mapping_[i].index == index && mapping_[i].subindex == subindex) return i;
  }
  throw CanopenError("object " + format_address(index, subindex) + " is not in this PDO mapping");
}

bool PdoPayload::assign(std::span<const std::uint8_t> payload) noexcept {
  if (payload.size() < size_bytes_) return false;
  for (std::size_t i = 0; i < size_bytes_; ++i) bytes_[i] = payload[i];
  return true;
}

can::CanFrame PdoPayload::frame(std::uint32_t cob_id) const {
  if (!format_.fd) return can::CanFrame::classic(cob_id, bytes(), false);
  // bytes_ holds zeros past the mapped bytes: the FD padding.
  return can::CanFrame::fd_frame(cob_id, {bytes_.data(), frame_length()}, false, format_.bitrate_switch);
}

}  // namespace hil::canopen
