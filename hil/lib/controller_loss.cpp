#include "hil/lib/controller_loss.hpp"

#include <algorithm>
#include <string>

#include "drivers/canopen/emcy.hpp"

namespace hil::runner {
namespace {

bool is_drive(std::uint32_t node, const ControllerLossLayout& layout) {
  return std::find(layout.drive_node_ids.begin(), layout.drive_node_ids.end(), node) != layout.drive_node_ids.end();
}

// A fault EMCY of `node` (canopen::decode_emcy): its error code, 0 for
// any other frame and for the error reset (code 0).
std::uint16_t fault_code(const can::CanFrame& f, std::uint8_t node) {
  if (f.id != 0x080u + node) return 0;
  const auto m = canopen::decode_emcy(f);
  return m ? m->error_code : 0;
}

// The first row after `from_s` in which every drive's torque command is 0.
std::optional<double> truth_zero_after(const CsvTable& truth, std::size_t drives, double from_s) {
  if (!truth.has("t_s")) return std::nullopt;
  std::vector<const std::vector<double>*> tau;
  for (std::size_t j = 1; j <= drives; ++j) {
    const std::string col = "tau" + std::to_string(j) + "_command_nm";
    if (!truth.has(col)) return std::nullopt;
    tau.push_back(&truth.numbers(col));
  }
  const auto& t_s = truth.numbers("t_s");
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    if (t_s[i] <= from_s) continue;
    if (std::all_of(tau.begin(), tau.end(), [i](const auto* c) { return (*c)[i] == 0.0; })) return t_s[i] - from_s;
  }
  return std::nullopt;
}

}  // namespace

bool is_master_frame(const can::CanFrame& f, const ControllerLossLayout& layout) {
  if (f.extended) return false;
  if (f.id == 0x000 || f.id == 0x080) return f.id == 0x000 || f.length <= 1;  // NMT; SYNC (an EMCY of node 0 is not)
  if (f.id == 0x700u + layout.master_node_id) return true;
  const std::uint32_t fn = f.id & 0x780, node = f.id & 0x7F;
  const bool rpdo = fn == 0x200 || fn == 0x300 || fn == 0x400 || fn == 0x500;
  return (rpdo || fn == 0x600) && is_drive(node, layout);
}

ControllerLoss measure_controller_loss(std::span<const can::LogEntry> log, const CsvTable* truth,
                                       const ControllerLossLayout& layout) {
  ControllerLoss loss;
  for (const auto& e : log) {
    if (!is_master_frame(e.frame, layout)) continue;
    loss.master_seen = true;
    loss.last_master_frame_s = e.timestamp_s;
    if (e.frame.id == 0x080) ++loss.syncs;
  }
  loss.lost_at_s = loss.syncs > 0 ? static_cast<double>(loss.syncs - 1) * layout.period_s : 0.0;
  bool all = loss.master_seen;
  for (const std::uint8_t node : layout.drive_node_ids) {
    DriveReaction r;
    r.node_id = node;
    for (const auto& e : log) {
      if (!loss.master_seen || e.timestamp_s < loss.last_master_frame_s) continue;
      if (const std::uint16_t code = fault_code(e.frame, node)) {
        r.emcy_code = code;
        r.torque_zero_after_s = e.timestamp_s - loss.last_master_frame_s;
        break;
      }
    }
    all = all && r.torque_zero_after_s.has_value();
    if (r.torque_zero_after_s && (!loss.torque_zero_after_s || *r.torque_zero_after_s > *loss.torque_zero_after_s))
      loss.torque_zero_after_s = r.torque_zero_after_s;
    loss.drives.push_back(r);
  }
  if (!all) loss.torque_zero_after_s.reset();
  if (truth && loss.syncs > 0) loss.truth_torque_zero_after_s = truth_zero_after(*truth, layout.drive_node_ids.size(), loss.lost_at_s);
  return loss;
}

}  // namespace hil::runner
