// PDO mapping entries (0x1600/0x1A00 values: index<<16 | sub<<8 | bits) and
// the payload codec both sides use: the device packs/unpacks its OD through
// the mapping; the master builds RPDOs and parses TPDOs from the same
// mapping list it configured, so the two can never disagree.
//
// Mapped objects are packed LSB first in mapping order (CiA 301, 7.4.7.1);
// bit lengths need not be multiples of 8 (BOOLEAN maps as 1 bit).
//
// Frame format (PdoFrameFormat): classic CAN by default, a PDO of at most
// 8 bytes in a classic frame of exactly its mapped bytes. On a CAN FD bus
// (CiA 1301, CANopen FD) a PDO may map up to 64 bytes and goes in an FD
// frame; FD lengths are 0..8, 12, 16, 20, 24, 32, 48, 64, so a mapping of
// another byte count is sent in the next FD length, the mapped bytes first
// and zero bytes after them (our choice of padding value; a receiver reads
// only the mapped bytes and ignores the rest, whatever their value).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "drivers/can/can_frame.hpp"
#include "drivers/canopen/common.hpp"

namespace hil::canopen {

/// One mapping entry.
struct PdoMapEntry {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint8_t bits = 0;  ///< length of the mapped object in bits

  /// Value of a 0x16xx/0x1Axx sub-index: index<<16 | sub<<8 | bits.
  constexpr std::uint32_t raw() const {
    return (std::uint32_t{index} << 16) | (std::uint32_t{subindex} << 8) | bits;
  }
  static constexpr PdoMapEntry from_raw(std::uint32_t raw) {
    return {static_cast<std::uint16_t>(raw >> 16), static_cast<std::uint8_t>(raw >> 8),
            static_cast<std::uint8_t>(raw)};
  }
  /// Dummy entries (index 0x0001..0x0007, sub 0) reserve space (CiA 301 7.4.7.1).
  constexpr bool is_dummy() const { return index >= 0x0001 && index <= 0x0007 && subindex == 0; }
  friend constexpr bool operator==(const PdoMapEntry&, const PdoMapEntry&) = default;
};

using PdoMapping = std::vector<PdoMapEntry>;

/// Max payload of a classic-CAN PDO.
inline constexpr std::size_t kMaxPdoBits = 64;
/// Max payload of a CAN FD PDO (CiA 1301: 64 bytes).
inline constexpr std::size_t kMaxFdPdoBits = 8 * can::kMaxFdLength;

/// How a node's PDOs go on the wire (file comment). Received PDOs are
/// accepted in either format; only the sender's format is set here.
struct PdoFrameFormat {
  bool fd = false;              ///< CAN FD frames (CiA 1301); false: classic CAN
  bool bitrate_switch = false;  ///< FD only: BRS, the data phase at the data bit rate

  /// Classic CAN frames (the default).
  static constexpr PdoFrameFormat classic() noexcept { return {}; }
  /// CAN FD frames with bit-rate switching.
  static constexpr PdoFrameFormat fd_brs() noexcept { return {true, true}; }

  /// Most bits a mapping may hold: 64 classic, 512 CAN FD.
  constexpr std::size_t max_bits() const noexcept { return fd ? kMaxFdPdoBits : kMaxPdoBits; }
  /// Length on the wire of a PDO of `mapped_bytes`: the same on classic
  /// CAN; on CAN FD the smallest FD length >= it (64 for anything above).
  /// Never throws.
  std::size_t frame_length(std::size_t mapped_bytes) const noexcept;
  /// "classic CAN" or "CAN FD" (for messages).
  const char* name() const noexcept { return fd ? "CAN FD" : "classic CAN"; }
  friend constexpr bool operator==(const PdoFrameFormat&, const PdoFrameFormat&) = default;
};

/// The PDO frame of `mapped` bytes with `cob_id` in `format`: classic, or
/// FD (BRS as set) padded with zeros to format.frame_length(). Does not
/// check the COB-ID or the length (the frame is then invalid and a bus
/// refuses it). Never throws, never allocates; cycle-safe.
can::CanFrame make_pdo_frame(std::uint32_t cob_id, std::span<const std::uint8_t> mapped,
                             const PdoFrameFormat& format) noexcept;

/// Total bits of a mapping.
std::size_t total_bits(std::span<const PdoMapEntry> mapping) noexcept;
/// Payload bytes: ceil(total_bits / 8).
std::size_t payload_bytes(std::span<const PdoMapEntry> mapping) noexcept;

/// Copies `n_bits` from `src` at bit `src_bit` to `dst` at bit `dst_bit`
/// (LSB-first bit numbering within a little-endian byte string). Never throws.
void copy_bits(std::uint8_t* dst, std::size_t dst_bit, const std::uint8_t* src, std::size_t src_bit,
               std::size_t n_bits) noexcept;

/// Master-side view of one PDO payload laid out by a mapping.
///
/// Example (RPDO1 of a CST drive):
///   PdoPayload rpdo({{0x6040, 0, 16}, {0x6071, 0, 16}});
///   rpdo.set<std::uint16_t>(0x6040, 0, 0x000F);
///   rpdo.set<std::int16_t>(0x6071, 0, 250);
///   bus.send(rpdo.frame(cob::rpdo(1, node)));
class PdoPayload {
 public:
  /// Throws CanopenError if the mapping exceeds format.max_bits() (64
  /// classic, 512 CAN FD). `format` is how frame() builds the frame.
  /// Setup path.
  explicit PdoPayload(PdoMapping mapping, PdoFrameFormat format = {});

  const PdoMapping& mapping() const { return mapping_; }
  const PdoFrameFormat& format() const { return format_; }
  /// The mapped bytes: ceil(total bits / 8).
  std::size_t size_bytes() const { return size_bytes_; }
  /// Bytes of frame(): size_bytes() padded to the next FD length on CAN FD.
  std::size_t frame_length() const { return format_.frame_length(size_bytes_); }

  /// True if (index, sub) is in the mapping.
  bool contains(std::uint16_t index, std::uint8_t subindex) const noexcept;

  /// Sets the value of mapped object (index, sub); the value is truncated to
  /// the mapped bit length. Throws CanopenError if the object is not in the
  /// mapping (a programming error); otherwise never throws, may run in the cycle.
  template <class T>
  void set(std::uint16_t index, std::uint8_t subindex, T value) {
    set_position(position_of(index, subindex), value);
  }
  /// Reads mapped object (index, sub) as T (sign-extended from the mapped
  /// bit length for signed T). Throws CanopenError if not in the mapping.
  template <class T>
  T get(std::uint16_t index, std::uint8_t subindex) const {
    return get_position<T>(position_of(index, subindex));
  }

  /// By mapping position (0-based). Positions past the end are ignored /
  /// read 0. Never throws.
  template <class T>
  void set_position(std::size_t position, T value) noexcept {
    static_assert(std::is_arithmetic_v<T>);
    if (position >= mapping_.size()) return;
    std::uint8_t raw[8] = {};
    if constexpr (std::is_same_v<T, bool>) {
      raw[0] = value ? 1 : 0;
    } else {
      put_le<T>(raw, value);
    }
    const std::size_t n = std::min<std::size_t>(mapping_[position].bits, 8 * sizeof(T));
    std::array<std::uint8_t, 8> zero{};
    copy_bits(bytes_.data(), offsets_[position], zero.data(), 0, mapping_[position].bits);
    copy_bits(bytes_.data(), offsets_[position], raw, 0, n);
  }
  template <class T>
  T get_position(std::size_t position) const noexcept {
    static_assert(std::is_arithmetic_v<T>);
    if (position >= mapping_.size()) return T{};
    std::uint8_t raw[8] = {};
    const std::size_t n = std::min<std::size_t>(mapping_[position].bits, 8 * sizeof(T));
    copy_bits(raw, 0, bytes_.data(), offsets_[position], n);
    if constexpr (std::is_signed_v<T> && std::is_integral_v<T>) {
      if (n > 0 && n < 8 * sizeof(T) && (raw[(n - 1) / 8] >> ((n - 1) % 8) & 1)) {
        for (std::size_t b = n; b < 8 * sizeof(T); ++b) raw[b / 8] |= std::uint8_t(1u << (b % 8));
      }
    }
    if constexpr (std::is_same_v<T, bool>) {
      return raw[0] != 0;
    } else {
      return get_le<T>(raw);
    }
  }

  /// Takes a received payload (classic or FD). Returns false (and keeps
  /// the previous values) if it is shorter than the mapping; longer
  /// payloads are accepted (extra bytes, e.g. FD padding, ignored). Never
  /// throws; may run in the cycle.
  bool assign(std::span<const std::uint8_t> payload) noexcept;

  std::span<const std::uint8_t> bytes() const { return {bytes_.data(), size_bytes_}; }
  /// The frame with this payload in format(): classic, or CAN FD padded to
  /// frame_length(). May run in the cycle (a COB-ID above 0x7FF gives an
  /// extended frame and one above 29 bits throws CanFrameError, as
  /// CanFrame::classic does: check it at setup).
  can::CanFrame frame(std::uint32_t cob_id) const;

 private:
  std::size_t position_of(std::uint16_t index, std::uint8_t subindex) const;

  PdoMapping mapping_;
  PdoFrameFormat format_;
  std::vector<std::size_t> offsets_;  // bit offset of each entry
  std::size_t size_bytes_ = 0;
  std::array<std::uint8_t, can::kMaxFdLength> bytes_{};
};

}  // namespace hil::canopen
