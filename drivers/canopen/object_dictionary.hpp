// The object dictionary (CiA 301, 7.4) as data.
//
// One table of objects per device: each entry has index, sub-index, name,
// data type, access, PDO-mappability, default and optional limits (the same
// fields an EDS carries, see eds.hpp). Values are stored as their
// little-endian wire bytes, so the SDO server and the PDO engine copy bytes
// and typed access (`od.get<std::int16_t>(0x6071, 0)`) decodes them.
//
// Writes go through one checked path: access rights by origin, length, range,
// then every write hook registered for the index (a hook may refuse with an
// abort code), then the store, then the post-write callbacks. A device reacts
// to its controlword by a post-write callback on 0x6040; the PDO engine
// refuses mapping changes in the wrong state by a write hook on 0x1600.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "drivers/canopen/common.hpp"
#include "drivers/canopen/sdo_abort.hpp"

namespace hil::canopen {

/// Wrong use of the object dictionary (duplicate object, missing object in a
/// typed get, C++ type that does not match the entry's data type, default
/// outside the limits). Setup-path error; the message names the object.
class OdError : public CanopenError {
 public:
  explicit OdError(const std::string& what, std::error_code code = Errc::kConfig)
      : CanopenError(what, code) {}
};

/// CiA 301 basic data types with their DEFTYPE indices (EDS DataType).
enum class DataType : std::uint16_t {
  kBoolean = 0x0001,
  kInteger8 = 0x0002,
  kInteger16 = 0x0003,
  kInteger32 = 0x0004,
  kUnsigned8 = 0x0005,
  kUnsigned16 = 0x0006,
  kUnsigned32 = 0x0007,
  kReal32 = 0x0008,
  kVisibleString = 0x0009,
};

/// Size of a value in bytes on the wire (BOOLEAN: 1); 0 for VISIBLE_STRING
/// (variable length).
std::size_t size_bytes(DataType type) noexcept;
/// Size of a value in a PDO mapping, in bits (BOOLEAN: 1; else 8*size).
std::size_t size_bits(DataType type) noexcept;
/// "UNSIGNED16" etc.
const char* to_string(DataType type) noexcept;

/// Access type as in an EDS: ro, wo, rw, rwr (rw, mapped in TPDOs), rww (rw,
/// mapped in RPDOs), const (read-only, never changes).
enum class Access : std::uint8_t { kRo, kWo, kRw, kRwr, kRww, kConst };
const char* to_string(Access access) noexcept;  ///< "ro", "rw", ...
bool is_readable(Access access) noexcept;
bool is_writable(Access access) noexcept;

/// EDS object types.
enum class ObjectKind : std::uint8_t { kVar = 0x07, kArray = 0x08, kRecord = 0x09 };

/// A literal in an OD definition: integers (any type up to UNSIGNED32/INTEGER32)
/// as int64, REAL32 as double, VISIBLE_STRING as string. The entry's
/// DataType decides the encoding; a literal that does not fit throws OdError
/// when the object is added.
using OdLiteral = std::variant<std::int64_t, double, std::string>;

/// One sub-index of an object (the only one, sub 0, for a VAR).
struct OdEntry {
  std::uint8_t subindex = 0;
  std::string name;
  DataType type = DataType::kUnsigned8;
  Access access = Access::kRo;
  bool pdo_mappable = false;
  OdLiteral default_value = std::int64_t{0};
  std::optional<OdLiteral> low_limit;   ///< inclusive; numeric types only
  std::optional<OdLiteral> high_limit;  ///< inclusive; numeric types only
};

/// One object (index) with its entries, as in one [XXXX] EDS section.
struct OdObject {
  std::uint16_t index = 0;
  std::string name;
  ObjectKind kind = ObjectKind::kVar;
  std::vector<OdEntry> entries;  ///< sorted by subindex; for ARRAY/RECORD sub 0 = highest sub-index

  /// A VAR (one entry at sub 0 named like the object).
  static OdObject variable(std::uint16_t index, std::string name, DataType type, Access access,
                           OdLiteral default_value = std::int64_t{0}, bool pdo_mappable = false,
                           std::optional<OdLiteral> low_limit = std::nullopt,
                           std::optional<OdLiteral> high_limit = std::nullopt);
  /// A RECORD: sub 0 "Highest sub-index supported" (UNSIGNED8, const) is
  /// added from the largest sub-index in `entries`.
  static OdObject record(std::uint16_t index, std::string name, std::vector<OdEntry> entries);
  /// An ARRAY of `count` entries of one type at sub 1..count, named
  /// "<name prefix> 1".."<name prefix> N"; sub 0 (UNSIGNED8) has `sub0_access`
  /// (ro normally; rw e.g. for 0x1003 where writing 0 clears).
  static OdObject array(std::uint16_t index, std::string name, std::uint8_t count,
                        const std::string& name_prefix, DataType type, Access access,
                        OdLiteral default_value = std::int64_t{0}, bool pdo_mappable = false,
                        Access sub0_access = Access::kConst);
};

/// Who is writing: access rights are checked for kSdo (write needs a
/// writable access type) and kRpdo (needs rw/rww/wo and mappable); kLocal
/// (the device application itself) skips the access check but not the
/// length/range checks. Hooks see the origin.
enum class WriteOrigin : std::uint8_t { kSdo, kRpdo, kLocal };

/// What a write hook sees: the new value's bytes before they are stored.
struct OdWrite {
  std::uint16_t index;
  std::uint8_t subindex;
  std::span<const std::uint8_t> data;  ///< new value, little-endian
  WriteOrigin origin;
};

/// Called before a write is stored; return SdoAbortCode::kOk to accept, any
/// other code to refuse (the SDO server sends it as the abort code). Must
/// not throw; runs in the cycle for RPDO writes.
using WriteHook = std::function<SdoAbortCode(const OdWrite&)>;
/// Called after a write was stored. Must not throw.
using WrittenCallback = std::function<void(std::uint16_t index, std::uint8_t subindex, WriteOrigin)>;

/// C++ type <-> DataType for typed access.
template <class T>
struct OdTypeOf;
template <> struct OdTypeOf<bool> { static constexpr DataType value = DataType::kBoolean; };
template <> struct OdTypeOf<std::int8_t> { static constexpr DataType value = DataType::kInteger8; };
template <> struct OdTypeOf<std::int16_t> { static constexpr DataType value = DataType::kInteger16; };
template <> struct OdTypeOf<std::int32_t> { static constexpr DataType value = DataType::kInteger32; };
template <> struct OdTypeOf<std::uint8_t> { static constexpr DataType value = DataType::kUnsigned8; };
template <> struct OdTypeOf<std::uint16_t> { static constexpr DataType value = DataType::kUnsigned16; };
template <> struct OdTypeOf<std::uint32_t> { static constexpr DataType value = DataType::kUnsigned32; };
template <> struct OdTypeOf<float> { static constexpr DataType value = DataType::kReal32; };
template <> struct OdTypeOf<std::string> { static constexpr DataType value = DataType::kVisibleString; };

class ObjectDictionary {
 public:
  ObjectDictionary() = default;
  // Hooks may capture pointers to services bound to this OD: not copyable.
  ObjectDictionary(const ObjectDictionary&) = delete;
  ObjectDictionary& operator=(const ObjectDictionary&) = delete;
  ObjectDictionary(ObjectDictionary&&) = default;
  ObjectDictionary& operator=(ObjectDictionary&&) = default;

  /// Adds an object; its values start at their defaults. Throws OdError on a
  /// duplicate index, duplicate sub-index, a default/limit that does not fit
  /// the type, or a default outside [low, high]. Setup path.
  void add(OdObject object);

  /// Replaces the default (and current value) of an existing entry, e.g. a
  /// device's PDO mapping over the standard communication objects. Throws
  /// OdError if missing or the literal does not fit. Setup path.
  void set_default(std::uint16_t index, std::uint8_t subindex, OdLiteral value);

  bool contains(std::uint16_t index) const;
  bool contains(std::uint16_t index, std::uint8_t subindex) const;
  /// Definition of an object / entry, nullptr if missing. Never throws.
  const OdObject* object(std::uint16_t index) const noexcept;
  const OdEntry* entry(std::uint16_t index, std::uint8_t subindex) const noexcept;
  /// All objects, ordered by index (for EDS generation).
  const std::map<std::uint16_t, OdObject>& objects() const { return objects_; }

  /// kOk if the entry exists and `origin` may read it, else
  /// kObjectDoesNotExist / kSubindexDoesNotExist / kWriteOnly. Never throws.
  SdoAbortCode check_read(std::uint16_t index, std::uint8_t subindex,
                          WriteOrigin origin = WriteOrigin::kSdo) const noexcept;
  /// The stored bytes (empty span if missing). Valid until the next write
  /// of that entry. Never throws; may run in the cycle.
  std::span<const std::uint8_t> bytes(std::uint16_t index, std::uint8_t subindex) const noexcept;

  /// The checked write path (see file comment). Checks in this order:
  /// existence (kObjectDoesNotExist / kSubindexDoesNotExist), access for the
  /// origin (kReadOnly; kNotMappable for an RPDO write to an unmappable
  /// entry), length (kLengthMismatch unless exactly the type's size; strings
  /// any length), range (kValueRange), hooks. Returns kOk when stored.
  /// Never throws; may run in the cycle.
  SdoAbortCode write(std::uint16_t index, std::uint8_t subindex, std::span<const std::uint8_t> data,
                     WriteOrigin origin) noexcept;

  /// Typed read. Throws OdError if the entry is missing or T does not match
  /// its data type (programming errors); otherwise never throws, so a
  /// device may call it in the cycle on entries it defined.
  template <class T>
  T get(std::uint16_t index, std::uint8_t subindex) const {
    const std::span<const std::uint8_t> b = typed_bytes(index, subindex, OdTypeOf<T>::value);
    if constexpr (std::is_same_v<T, std::string>) {
      return std::string(b.begin(), b.end());
    } else if constexpr (std::is_same_v<T, bool>) {
      return b[0] != 0;
    } else {
      return get_le<T>(b.data());
    }
  }

  /// Typed write through the checked path (default origin kLocal: the
  /// application writing its own objects; hooks run). Returns the abort
  /// code (kOk when stored). Throws OdError only if T does not match the
  /// entry's data type or the entry is missing.
  template <class T>
  SdoAbortCode set(std::uint16_t index, std::uint8_t subindex, const T& value,
                   WriteOrigin origin = WriteOrigin::kLocal) {
    (void)typed_bytes(index, subindex, OdTypeOf<T>::value);
    if constexpr (std::is_same_v<T, std::string>) {
      return write(index, subindex,
                   {reinterpret_cast<const std::uint8_t*>(value.data()), value.size()}, origin);
    } else if constexpr (std::is_same_v<T, bool>) {
      const std::uint8_t b = value ? 1 : 0;
      return write(index, subindex, {&b, 1}, origin);
    } else {
      std::uint8_t b[sizeof(T)];
      put_le<T>(b, value);
      return write(index, subindex, {b, sizeof(T)}, origin);
    }
  }

  /// Stores bytes without access check or hooks (used by services that own
  /// an entry, e.g. the EMCY producer keeping 0x1001/0x1003, or a device
  /// updating a read-only actual value cheaply). Length must match the type
  /// (strings: any). Returns false if missing or wrong length. Never throws.
  bool store(std::uint16_t index, std::uint8_t subindex, std::span<const std::uint8_t> data) noexcept;
  /// Typed `store` (no hooks, no access check). Throws OdError on type mismatch.
  template <class T>
  void put(std::uint16_t index, std::uint8_t subindex, const T& value) {
    (void)typed_bytes(index, subindex, OdTypeOf<T>::value);
    if constexpr (std::is_same_v<T, std::string>) {
      store(index, subindex, {reinterpret_cast<const std::uint8_t*>(value.data()), value.size()});
    } else if constexpr (std::is_same_v<T, bool>) {
      const std::uint8_t b = value ? 1 : 0;
      store(index, subindex, {&b, 1});
    } else {
      std::uint8_t b[sizeof(T)];
      put_le<T>(b, value);
      store(index, subindex, {b, sizeof(T)});
    }
  }

  /// Registers a hook run before writes to any sub-index of `index`
  /// (several hooks per index: all must accept). Setup path.
  void add_write_hook(std::uint16_t index, WriteHook hook);
  /// Registers a callback run after a write to `index` was stored.
  void add_written_callback(std::uint16_t index, WrittenCallback callback);

  /// Restores the defaults of all objects with first <= index <= last
  /// (NMT reset communication: 0x1000..0x1FFF; reset node: everything).
  /// No hooks run. Never throws.
  void reset_to_defaults(std::uint16_t first = 0x0000, std::uint16_t last = 0xFFFF) noexcept;

  /// Encodes a literal as the wire bytes of `type`; throws OdError naming
  /// `what` if it does not fit.
  static std::vector<std::uint8_t> encode_literal(const OdLiteral& value, DataType type,
                                                  const std::string& what);
  /// Numeric value of wire bytes as double (for range checks and display);
  /// 0 for strings.
  static double decode_numeric(std::span<const std::uint8_t> data, DataType type) noexcept;

 private:
  struct Slot {
    std::uint16_t index;
    const OdEntry* def;  // points into objects_ (std::map nodes are stable)
    std::vector<std::uint8_t> value;
    std::vector<std::uint8_t> default_bytes;
    std::optional<double> low, high;
  };
  static std::uint32_t key(std::uint16_t index, std::uint8_t sub) {
    return (std::uint32_t{index} << 8) | sub;
  }
  std::span<const std::uint8_t> typed_bytes(std::uint16_t index, std::uint8_t subindex,
                                            DataType expected) const;

  std::map<std::uint16_t, OdObject> objects_;
  std::map<std::uint32_t, Slot> slots_;
  std::map<std::uint16_t, std::vector<WriteHook>> hooks_;
  std::map<std::uint16_t, std::vector<WrittenCallback>> written_;
};

}  // namespace hil::canopen
