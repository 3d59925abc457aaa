#include "drivers/canopen/emcy.hpp"

#include <algorithm>

#include "drivers/canopen/communication_objects.hpp"

namespace hil::canopen {

can::CanFrame make_emcy_frame(const EmcyMessage& m) {
  validate_node_id(m.node, "EMCY node ID");
  std::uint8_t d[8] = {};
  put_le<std::uint16_t>(d, m.error_code);
  d[2] = m.error_register;
  std::copy(m.manufacturer.begin(), m.manufacturer.end(), d + 3);
  return can::CanFrame::classic(cob::emcy(m.node), {d, 8});
}

std::optional<EmcyMessage> decode_emcy(const can::CanFrame& f) noexcept {
  if (f.extended || f.rtr || f.id <= cob::kEmcyBase || f.id > cob::kEmcyBase + kMaxNodeId) {
    return std::nullopt;
  }
  if (f.length != 8) return std::nullopt;
  EmcyMessage m;
  m.node = static_cast<NodeId>(f.id - cob::kEmcyBase);
  m.error_code = get_le<std::uint16_t>(f.data.data());
  m.error_register = f.data[2];
  std::copy(f.data.begin() + 3, f.data.begin() + 8, m.manufacturer.begin());
  return m;
}

EmcyProducer::EmcyProducer(ObjectDictionary& od, can::CanBus& bus, NodeId node_id)
    : od_(od), bus_(bus), node_id_(node_id) {
  validate_node_id(node_id, "EMCY producer node ID");
  if (!od.contains(od::kErrorRegister, 0) || !od.contains(od::kPredefinedErrorField, 0)) {
    throw CanopenError("EMCY producer needs 0x1001 and 0x1003 in the object dictionary "
                       "(call add_communication_objects first)");
  }
  od_.add_write_hook(od::kPredefinedErrorField, [](const OdWrite& w) {
    if (w.subindex == 0 && !(w.data.size() == 1 && w.data[0] == 0)) return SdoAbortCode::kValueRange;
    return SdoAbortCode::kOk;
  });
  od_.add_written_callback(od::kPredefinedErrorField,
                           [this](std::uint16_t, std::uint8_t sub, WriteOrigin) {
                             if (sub != 0) return;
                             const OdObject* o = od_.object(od::kPredefinedErrorField);
                             for (const OdEntry& e : o->entries) {
                               if (e.subindex != 0) od_.put<std::uint32_t>(o->index, e.subindex, 0);
                             }
                           });
}

std::uint8_t EmcyProducer::error_register() const noexcept {
  std::uint8_t r = 0;
  for (std::uint8_t b : active_bits_) r |= b;
  if (!active_codes_.empty()) r |= error_register::kGeneric;
  return r;
}

void EmcyProducer::update_register() noexcept {
  const std::uint8_t r = error_register();
  od_.store(od::kErrorRegister, 0, {&r, 1});
}

void EmcyProducer::push_history(std::uint32_t value) noexcept {
  const OdObject* o = od_.object(od::kPredefinedErrorField);
  if (!o) return;
  const std::uint8_t capacity = static_cast<std::uint8_t>(o->entries.size() - 1);
  if (capacity == 0) return;
  // Shift older entries down: sub 1 is the newest.
  for (std::uint8_t s = capacity; s > 1; --s) {
    const auto prev = od_.bytes(o->index, static_cast<std::uint8_t>(s - 1));
    std::uint8_t copy[4] = {};
    std::copy(prev.begin(), prev.end(), copy);
    od_.store(o->index, s, {copy, 4});
  }
  std::uint8_t v[4];
  put_le<std::uint32_t>(v, value);
  od_.store(o->index, 1, {v, 4});
  const auto count_bytes = od_.bytes(o->index, 0);
  std::uint8_t count = count_bytes.empty() ? 0 : count_bytes[0];
  if (count < capacity) ++count;
  od_.store(o->index, 0, {&count, 1});
}

bool EmcyProducer::send(std::uint16_t code, std::array<std::uint8_t, 5> manufacturer) noexcept {
  if (!enabled_) return false;
  can::CanFrame frame;  // node ID checked (1..127) in the constructor
  frame.id = cob::emcy(node_id_);
  frame.length = 8;
  put_le<std::uint16_t>(frame.data.data(), code);
  frame.data[2] = error_register();
  std::copy(manufacturer.begin(), manufacturer.end(), frame.data.begin() + 3);
  return !send_counters_.record(bus_.try_send(frame));
}

bool EmcyProducer::report(std::uint16_t error_code, std::uint8_t register_bits,
                          std::array<std::uint8_t, 5> manufacturer) {
  if (error_code == emcy_code::kErrorReset || active(error_code)) return false;
  // Kept: the only allocation of the cycle path (a new active error); out of
  // memory drops the report instead of ending the process. No send here.
  try {
    active_codes_.push_back(error_code);
    active_bits_.push_back(register_bits);
  } catch (...) {
    return false;
  }
  update_register();
  // 0x1003 entry: error code in the low 16 bits, manufacturer bytes 0..1 high.
  push_history(std::uint32_t{error_code} | (std::uint32_t{manufacturer[0]} << 16) |
               (std::uint32_t{manufacturer[1]} << 24));
  return send(error_code, manufacturer);
}

bool EmcyProducer::clear(std::uint16_t error_code) {
  auto it = std::find(active_codes_.begin(), active_codes_.end(), error_code);
  if (it == active_codes_.end()) return false;
  const auto pos = it - active_codes_.begin();
  active_codes_.erase(it);
  active_bits_.erase(active_bits_.begin() + pos);
  update_register();
  if (!active_codes_.empty()) return false;
  return send(emcy_code::kErrorReset, {});
}

bool EmcyProducer::clear_all(bool force) {
  const bool any = !active_codes_.empty();
  active_codes_.clear();
  active_bits_.clear();
  update_register();
  if (!any && !force) return false;
  return send(emcy_code::kErrorReset, {});
}

bool EmcyProducer::active(std::uint16_t error_code) const noexcept {
  return std::find(active_codes_.begin(), active_codes_.end(), error_code) != active_codes_.end();
}

void EmcyProducer::reset() noexcept {
  active_codes_.clear();
  active_bits_.clear();
  update_register();
}

bool EmcyConsumer::handle(const can::CanFrame& frame, std::uint64_t now_us) noexcept {
  if (frame.extended || frame.rtr || frame.id <= cob::kEmcyBase ||
      frame.id > cob::kEmcyBase + kMaxNodeId) {
    return false;
  }
  const std::optional<EmcyMessage> m = decode_emcy(frame);
  if (!m) {
    ++bad_frames_;
    return true;
  }
  last_[m->node] = *m;
  if (on_emcy_) {
    // Kept: the application's callback must not stop the receive loop.
    try {
      on_emcy_(*m, now_us);
    } catch (...) {
    }
  }
  return true;
}

std::optional<EmcyMessage> EmcyConsumer::last(NodeId node) const noexcept {
  if (node > kMaxNodeId) return std::nullopt;
  return last_[node];
}

}  // namespace hil::canopen
