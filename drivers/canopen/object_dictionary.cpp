#include "drivers/canopen/object_dictionary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hil::canopen {

std::size_t size_bytes(DataType type) noexcept {
  switch (type) {
    case DataType::kBoolean:
    case DataType::kInteger8:
    case DataType::kUnsigned8: return 1;
    case DataType::kInteger16:
    case DataType::kUnsigned16: return 2;
    case DataType::kInteger32:
    case DataType::kUnsigned32:
    case DataType::kReal32: return 4;
    case DataType::kVisibleString: return 0;
  }
  return 0;
}

std::size_t size_bits(DataType type) noexcept {
  return type == DataType::kBoolean ? 1 : 8 * size_bytes(type);
}

const char* to_string(DataType type) noexcept {
  switch (type) {
    case DataType::kBoolean: return "BOOLEAN";
    case DataType::kInteger8: return "INTEGER8";
    case DataType::kInteger16: return "INTEGER16";
    case DataType::kInteger32: return "INTEGER32";
    case DataType::kUnsigned8: return "UNSIGNED8";
    case DataType::kUnsigned16: return "UNSIGNED16";
    case DataType::kUnsigned32: return "UNSIGNED32";
    case DataType::kReal32: return "REAL32";
    case DataType::kVisibleString: return "VISIBLE_STRING";
  }
  return "?";
}

const char* to_string(Access access) noexcept {
  switch (access) {
    case Access::kRo: return "ro";
    case Access::kWo: return "wo";
    case Access::kRw: return "rw";
    case Access::kRwr: return "rwr";
    case Access::kRww: return "rww";
    case Access::kConst: return "const";
  }
  return "?";
}

bool is_readable(Access access) noexcept { return access != Access::kWo; }
bool is_writable(Access access) noexcept {
  return access == Access::kWo || access == Access::kRw || access == Access::kRwr ||
         access == Access::kRww;
}

OdObject OdObject::variable(std::uint16_t index, std::string name, DataType type, Access access,
                            OdLiteral default_value, bool pdo_mappable,
                            std::optional<OdLiteral> low_limit, std::optional<OdLiteral> high_limit) {
  OdObject o;
  o.index = index;
  o.name = name;
  o.kind = ObjectKind::kVar;
  o.entries.push_back(OdEntry{0, std::move(name), type, access, pdo_mappable,
                              std::move(default_value), std::move(low_limit),
                              std::move(high_limit)});
  return o;
}

OdObject OdObject::record(std::uint16_t index, std::string name, std::vector<OdEntry> entries) {
  OdObject o;
  o.index = index;
  o.name = std::move(name);
  o.kind = ObjectKind::kRecord;
  std::uint8_t highest = 0;
  for (const auto& e : entries) highest = std::max(highest, e.subindex);
  o.entries.push_back(OdEntry{0, "Highest sub-index supported", DataType::kUnsigned8,
                              Access::kConst, false, std::int64_t{highest}, {}, {}});
  for (auto& e : entries) o.entries.push_back(std::move(e));
  return o;
}

OdObject OdObject::array(std::uint16_t index, std::string name, std::uint8_t count,
                         const std::string& name_prefix, DataType type, Access access,
                         OdLiteral default_value, bool pdo_mappable, Access sub0_access) {
  OdObject o;
  o.index = index;
  o.name = std::move(name);
  o.kind = ObjectKind::kArray;
  o.entries.push_back(OdEntry{0, "Number of entries", DataType::kUnsigned8, sub0_access, false,
                              std::int64_t{count}, {}, {}});
  for (unsigned s = 1; s <= count; ++s) {
    o.entries.push_back(OdEntry{static_cast<std::uint8_t>(s), name_prefix + " " + std::to_string(s),
                                type, access, pdo_mappable, default_value, {}, {}});
  }
  return o;
}

namespace {

std::string literal_text(const OdLiteral& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) return std::to_string(*d);
  return "\"" + std::get<std::string>(v) + "\"";
}

template <class T>
void put_checked_int(std::vector<std::uint8_t>& out, std::int64_t v, DataType type,
                     const std::string& what) {
  if (v < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
      v > static_cast<std::int64_t>(std::numeric_limits<T>::max())) {
    throw OdError(what + ": value " + std::to_string(v) + " does not fit " + to_string(type));
  }
  out.resize(sizeof(T));
  put_le<T>(out.data(), static_cast<T>(v));
}

}  // namespace

std::vector<std::uint8_t> ObjectDictionary::encode_literal(const OdLiteral& value, DataType type,
                                                           const std::string& what) {
  std::vector<std::uint8_t> out;
  if (type == DataType::kVisibleString) {
    const auto* s = std::get_if<std::string>(&value);
    if (!s) throw OdError(what + ": VISIBLE_STRING needs a string literal, got " + literal_text(value));
    out.assign(s->begin(), s->end());
    return out;
  }
  if (std::holds_alternative<std::string>(value)) {
    throw OdError(what + ": " + to_string(type) + " needs a number, got " + literal_text(value));
  }
  if (type == DataType::kReal32) {
    const double d = std::holds_alternative<double>(value)
                         ? std::get<double>(value)
                         : static_cast<double>(std::get<std::int64_t>(value));
    out.resize(4);
    put_le<float>(out.data(), static_cast<float>(d));
    return out;
  }
  std::int64_t i = 0;
  if (const auto* d = std::get_if<double>(&value)) {
    if (std::floor(*d) != *d) {
      throw OdError(what + ": " + to_string(type) + " needs an integer, got " + literal_text(value));
    }
    i = static_cast<std::int64_t>(*d);
  } else {
    i = std::get<std::int64_t>(value);
  }
  switch (type) {
    case DataType::kBoolean:
      if (i != 0 && i != 1) throw OdError(what + ": BOOLEAN must be 0 or 1, got " + std::to_string(i));
      out = {static_cast<std::uint8_t>(i)};
      break;
    case DataType::kInteger8: put_checked_int<std::int8_t>(out, i, type, what); break;
    case DataType::kInteger16: put_checked_int<std::int16_t>(out, i, type, what); break;
    case DataType::kInteger32: put_checked_int<std::int32_t>(out, i, type, what); break;
    case DataType::kUnsigned8: put_checked_int<std::uint8_t>(out, i, type, what); break;
    case DataType::kUnsigned16: put_checked_int<std::uint16_t>(out, i, type, what); break;
    case DataType::kUnsigned32: put_checked_int<std::uint32_t>(out, i, type, what); break;
    default: break;
  }
  return out;
}

double ObjectDictionary::decode_numeric(std::span<const std::uint8_t> d, DataType type) noexcept {
  if (d.size() < size_bytes(type)) return 0.0;
  switch (type) {
    case DataType::kBoolean: return d[0] != 0 ? 1.0 : 0.0;
    case DataType::kInteger8: return get_le<std::int8_t>(d.data());
    case DataType::kInteger16: return get_le<std::int16_t>(d.data());
    case DataType::kInteger32: return get_le<std::int32_t>(d.data());
    case DataType::kUnsigned8: return get_le<std::uint8_t>(d.data());
    case DataType::kUnsigned16: return get_le<std::uint16_t>(d.data());
    case DataType::kUnsigned32: return get_le<std::uint32_t>(d.data());
    case DataType::kReal32: return get_le<float>(d.data());
    case DataType::kVisibleString: return 0.0;
  }
  return 0.0;
}

void ObjectDictionary::add(OdObject object) {
  const std::string obj_name = format_address(object.index, 0).substr(0, 6) + " \"" + object.name + "\"";
  if (objects_.count(object.index)) throw OdError("object " + obj_name + " is defined twice");
  if (object.entries.empty()) throw OdError("object " + obj_name + " has no entries");
  std::sort(object.entries.begin(), object.entries.end(),
            [](const OdEntry& a, const OdEntry& b) { return a.subindex < b.subindex; });
  for (std::size_t i = 1; i < object.entries.size(); ++i) {
    if (object.entries[i].subindex == object.entries[i - 1].subindex) {
      throw OdError("object " + obj_name + ": sub-index " +
                    std::to_string(object.entries[i].subindex) + " is defined twice");
    }
  }
  if (object.kind == ObjectKind::kVar &&
      (object.entries.size() != 1 || object.entries[0].subindex != 0)) {
    throw OdError("object " + obj_name + " is a VAR and must have exactly one entry at sub-index 0");
  }
  // Validate all entries before inserting anything.
  std::vector<Slot> slots;
  for (const OdEntry& e : object.entries) {
    const std::string what = format_address(object.index, e.subindex) + " \"" + e.name + "\"";
    Slot s;
    s.index = object.index;
    s.def = nullptr;
    s.default_bytes = encode_literal(e.default_value, e.type, what + " default");
    s.value = s.default_bytes;
    if (e.type == DataType::kVisibleString && (e.low_limit || e.high_limit)) {
      throw OdError(what + ": VISIBLE_STRING entries take no limits");
    }
    if (e.low_limit) s.low = decode_numeric(encode_literal(*e.low_limit, e.type, what + " low limit"), e.type);
    if (e.high_limit) s.high = decode_numeric(encode_literal(*e.high_limit, e.type, what + " high limit"), e.type);
    if (s.low && s.high && *s.low > *s.high) throw OdError(what + ": low limit above high limit");
    const double dv = decode_numeric(s.default_bytes, e.type);
    if ((s.low && dv < *s.low) || (s.high && dv > *s.high)) {
      throw OdError(what + ": default " + literal_text(e.default_value) + " is outside its limits");
    }
    slots.push_back(std::move(s));
  }
  auto [it, ok] = objects_.emplace(object.index, std::move(object));
  (void)ok;
  for (std::size_t i = 0; i < it->second.entries.size(); ++i) {
    slots[i].def = &it->second.entries[i];
    slots_.emplace(key(it->first, it->second.entries[i].subindex), std::move(slots[i]));
  }
}

void ObjectDictionary::set_default(std::uint16_t index, std::uint8_t subindex, OdLiteral value) {
  auto it = slots_.find(key(index, subindex));
  if (it == slots_.end()) {
    throw OdError("set_default: object " + format_address(index, subindex) + " does not exist");
  }
  Slot& s = it->second;
  const std::string what = format_address(index, subindex) + " \"" + s.def->name + "\"";
  std::vector<std::uint8_t> bytes = encode_literal(value, s.def->type, what + " default");
  const double dv = decode_numeric(bytes, s.def->type);
  if ((s.low && dv < *s.low) || (s.high && dv > *s.high)) {
    throw OdError(what + ": default " + literal_text(value) + " is outside its limits");
  }
  // The definition is const to the outside; we own it.
  const_cast<OdEntry*>(s.def)->default_value = std::move(value);
  s.default_bytes = bytes;
  s.value = std::move(bytes);
}

bool ObjectDictionary::contains(std::uint16_t index) const { return objects_.count(index) != 0; }
bool ObjectDictionary::contains(std::uint16_t index, std::uint8_t subindex) const {
  return slots_.count(key(index, subindex)) != 0;
}

const OdObject* ObjectDictionary::object(std::uint16_t index) const noexcept {
  auto it = objects_.find(index);
  return it == objects_.end() ? nullptr : &it->second;
}

const OdEntry* ObjectDictionary::entry(std::uint16_t index, std::uint8_t subindex) const noexcept {
  auto it = slots_.find(key(index, subindex));
  return it == slots_.end() ? nullptr : it->second.def;
}

SdoAbortCode ObjectDictionary::check_read(std::uint16_t index, std::uint8_t subindex,
                                          WriteOrigin origin) const noexcept {
  auto it = slots_.find(key(index, subindex));
  if (it == slots_.end()) {
    return objects_.count(index) ? SdoAbortCode::kSubindexDoesNotExist
                                 : SdoAbortCode::kObjectDoesNotExist;
  }
  if (origin != WriteOrigin::kLocal && !is_readable(it->second.def->access)) {
    return SdoAbortCode::kWriteOnly;
  }
  return SdoAbortCode::kOk;
}

std::span<const std::uint8_t> ObjectDictionary::bytes(std::uint16_t index,
                                                      std::uint8_t subindex) const noexcept {
  auto it = slots_.find(key(index, subindex));
  if (it == slots_.end()) return {};
  return it->second.value;
}

SdoAbortCode ObjectDictionary::write(std::uint16_t index, std::uint8_t subindex,
                                     std::span<const std::uint8_t> data,
                                     WriteOrigin origin) noexcept {
  auto it = slots_.find(key(index, subindex));
  if (it == slots_.end()) {
    return objects_.count(index) ? SdoAbortCode::kSubindexDoesNotExist
                                 : SdoAbortCode::kObjectDoesNotExist;
  }
  Slot& s = it->second;
  const OdEntry& e = *s.def;
  if (origin == WriteOrigin::kRpdo && !e.pdo_mappable) return SdoAbortCode::kNotMappable;
  if (origin != WriteOrigin::kLocal && !is_writable(e.access)) return SdoAbortCode::kReadOnly;
  if (e.type == DataType::kVisibleString) {
    if (data.size() > 255) return SdoAbortCode::kLengthTooHigh;
  } else {
    if (data.size() != size_bytes(e.type)) return SdoAbortCode::kLengthMismatch;
    if (e.type == DataType::kBoolean && data[0] > 1) return SdoAbortCode::kValueRange;
    if (s.low || s.high) {
      const double v = decode_numeric(data, e.type);
      if ((s.low && v < *s.low) || (s.high && v > *s.high)) return SdoAbortCode::kValueRange;
    }
  }
  try {
    auto h = hooks_.find(index);
    if (h != hooks_.end()) {
      const OdWrite w{index, subindex, data, origin};
      for (const WriteHook& hook : h->second) {
        const SdoAbortCode code = hook(w);
        if (code != SdoAbortCode::kOk) return code;
      }
    }
    s.value.assign(data.begin(), data.end());
    auto c = written_.find(index);
    if (c != written_.end()) {
      for (const WrittenCallback& cb : c->second) cb(index, subindex, origin);
    }
  } catch (const Error& e) {
    return to_sdo_abort_code(e.code());  // a hook may throw SdoAbort or another hil::Error
  } catch (...) {
    // Kept: hooks and callbacks are the application's; out of memory or any
    // other failure answers "general error" (no send wrapped).
    return SdoAbortCode::kGeneralError;
  }
  return SdoAbortCode::kOk;
}

bool ObjectDictionary::store(std::uint16_t index, std::uint8_t subindex,
                             std::span<const std::uint8_t> data) noexcept {
  auto it = slots_.find(key(index, subindex));
  if (it == slots_.end()) return false;
  Slot& s = it->second;
  if (s.def->type != DataType::kVisibleString && data.size() != size_bytes(s.def->type)) return false;
  try {
    s.value.assign(data.begin(), data.end());
  } catch (...) {  // kept: out of memory refuses the store (no send wrapped)
    return false;
  }
  return true;
}

void ObjectDictionary::add_write_hook(std::uint16_t index, WriteHook hook) {
  hooks_[index].push_back(std::move(hook));
}

void ObjectDictionary::add_written_callback(std::uint16_t index, WrittenCallback callback) {
  written_[index].push_back(std::move(callback));
}

void ObjectDictionary::reset_to_defaults(std::uint16_t first, std::uint16_t last) noexcept {
  for (auto& [k, s] : slots_) {
    if (s.index >= first && s.index <= last) s.value = s.default_bytes;
  }
}

std::span<const std::uint8_t> ObjectDictionary::typed_bytes(std::uint16_t index,
                                                            std::uint8_t subindex,
                                                            DataType expected) const {
  auto it = slots_.find(key(index, subindex));
  if (it == slots_.end()) {
    throw OdError("object " + format_address(index, subindex) + " does not exist");
  }
  if (it->second.def->type != expected) {
    throw OdError("object " + format_address(index, subindex) + " \"" + it->second.def->name +
                  "\" is " + to_string(it->second.def->type) + ", accessed as " +
                  to_string(expected));
  }
  return it->second.value;
}

}  // namespace hil::canopen
