#include "drivers/ati/id_collision.hpp"

#include <algorithm>

#include "drivers/ati/ati_error.hpp"
#include "drivers/ati/protocol.hpp"

namespace hil::ati {
namespace {

void add_node(std::vector<CobIdUse>& out, std::uint8_t n) {
  if (n < 1 || n > 127)
    throw AtiConfigError("CANopen node id " + std::to_string(n) + " is outside 1..127");
  out.push_back({0x080u + n, "EMCY", n});
  for (unsigned k = 0; k < 4; ++k) {
    out.push_back({0x180u + 0x100u * k + n, "TPDO" + std::to_string(k + 1), n});
    out.push_back({0x200u + 0x100u * k + n, "RPDO" + std::to_string(k + 1), n});
  }
  out.push_back({0x580u + n, "SDO server->client (tx)", n});
  out.push_back({0x600u + n, "SDO client->server (rx)", n});
  out.push_back({0x700u + n, "heartbeat", n});
}

}  // namespace

std::vector<CobIdUse> canopen_cob_ids(std::span<const std::uint8_t> node_ids,
                                      std::uint8_t master_node_id) {
  std::vector<CobIdUse> out{{0x000, "NMT", 0}, {0x080, "SYNC", 0}, {0x100, "TIME", 0}};
  for (auto n : node_ids) add_node(out, n);
  add_node(out, master_node_id);
  return out;
}

std::vector<IdCollision> find_id_collisions(std::uint8_t base,
                                            std::span<const std::uint8_t> node_ids,
                                            std::uint8_t master_node_id) {
  require_valid_base(base);
  const auto uses = canopen_cob_ids(node_ids, master_node_id);
  std::vector<IdCollision> out;
  for (std::uint8_t op = 0; op < 16; ++op) {
    const auto id = make_id(base, op);
    for (const auto& u : uses)
      if (u.cob_id == id) out.push_back({id, u});
  }
  return out;
}

std::uint8_t suggest_free_base(std::span<const std::uint8_t> node_ids,
                               std::uint8_t master_node_id) {
  for (unsigned b = 1; b <= kMaxBase; ++b)
    if (find_id_collisions(static_cast<std::uint8_t>(b), node_ids, master_node_id).empty())
      return static_cast<std::uint8_t>(b);
  return 0;
}

void require_no_id_collision(std::uint8_t base, std::span<const std::uint8_t> node_ids,
                             std::uint8_t master_node_id) {
  const auto c = find_id_collisions(base, node_ids, master_node_id);
  if (c.empty()) return;
  const auto& first = c.front();
  std::string what = first.use.service;
  if (first.use.node != 0) what += " of CANopen node " + std::to_string(first.use.node);
  else what = "the CANopen " + what + " COB-ID";
  if (first.use.node == master_node_id && first.use.node != 0) what += " (the master)";
  std::string msg = "ATI base " + hex(base) + " uses " + hex(first.can_id, 3) + " which is " + what;
  if (c.size() > 1) msg += " (and " + std::to_string(c.size() - 1) + " more collisions)";
  const auto free = suggest_free_base(node_ids, master_node_id);
  if (free != 0) msg += "; choose e.g. base " + hex(free);
  else msg += "; no free base exists for this set of nodes";
  throw AtiConfigError(msg);
}

}  // namespace hil::ati
