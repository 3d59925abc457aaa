#include "drivers/canopen/local_node.hpp"

#include <vector>

#include "drivers/canopen/communication_objects.hpp"

namespace hil::canopen {

namespace {

std::unique_ptr<ObjectDictionary> take_od(ObjectDictionary&& od, const LocalNodeConfig& config) {
  validate_node_id(config.node_id, "LocalNode node ID");
  for (std::uint16_t index : {od::kDeviceType, od::kErrorRegister, od::kPredefinedErrorField,
                              od::kCobIdSync, od::kCommunicationCyclePeriod,
                              od::kConsumerHeartbeatTime, od::kProducerHeartbeatTime,
                              od::kIdentity}) {
    if (!od.contains(index)) {
      throw OdError("LocalNode: object " + format_address(index, 0).substr(0, 6) +
                    " is missing from the object dictionary (call add_communication_objects)");
    }
  }
  return std::make_unique<ObjectDictionary>(std::move(od));
}

std::vector<std::uint32_t> consumer_entries(const ObjectDictionary& od) {
  std::vector<std::uint32_t> entries;
  const OdObject* o = od.object(od::kConsumerHeartbeatTime);
  if (!o) return entries;
  for (const OdEntry& e : o->entries) {
    if (e.subindex == 0) continue;
    const auto b = od.bytes(o->index, e.subindex);
    if (b.size() == 4) entries.push_back(get_le<std::uint32_t>(b.data()));
  }
  return entries;
}

}  // namespace

LocalNode::LocalNode(can::CanBus& bus, ObjectDictionary od, LocalNodeConfig config)
    : bus_(bus),
      config_(config),
      od_(take_od(std::move(od), config)),
      emcy_(std::make_unique<EmcyProducer>(*od_, bus, config.node_id)),
      sdo_(*od_, bus, config.node_id),
      pdo_(*od_, bus, config.node_id, emcy_.get(), config.pdo_frames),
      nmt_(bus, config.node_id),
      hb_producer_(bus, config.node_id, 0) {
  od_->add_written_callback(od::kProducerHeartbeatTime, [this](std::uint16_t, std::uint8_t, WriteOrigin) {
    hb_producer_.set_period_ms(od_->get<std::uint16_t>(od::kProducerHeartbeatTime, 0));
  });
  // CiA 301 7.5.2.26: one node ID may appear only once in 0x1016.
  od_->add_write_hook(od::kConsumerHeartbeatTime, [this](const OdWrite& w) {
    if (w.subindex == 0 || w.data.size() != 4) return SdoAbortCode::kOk;
    const std::uint32_t v = get_le<std::uint32_t>(w.data.data());
    const unsigned node = (v >> 16) & 0xFF;
    if (node == 0 || (v & 0xFFFF) == 0) return SdoAbortCode::kOk;
    if (node > kMaxNodeId) return SdoAbortCode::kValueRange;
    const OdObject* o = od_->object(od::kConsumerHeartbeatTime);
    for (const OdEntry& e : o->entries) {
      if (e.subindex == 0 || e.subindex == w.subindex) continue;
      const std::uint32_t other = od_->get<std::uint32_t>(o->index, e.subindex);
      if (((other >> 16) & 0xFF) == node && (other & 0xFFFF) != 0) {
        return SdoAbortCode::kParameterIncompatible;
      }
    }
    return SdoAbortCode::kOk;
  });
  od_->add_written_callback(od::kConsumerHeartbeatTime, [this](std::uint16_t, std::uint8_t, WriteOrigin) {
    const auto entries = consumer_entries(*od_);
    hb_consumer_.configure(entries);
  });
  od_->add_write_hook(od::kCobIdSync, [](const OdWrite& w) {
    const std::uint32_t v = get_le<std::uint32_t>(w.data.data());
    // This node consumes SYNC only (bit 30 "generate" refused); 11-bit IDs.
    if ((v & 0x40000000u) || (v & cob::kExtendedBit) || (v & 0x1FFFFFFFu) > can::kMaxStandardId) {
      return SdoAbortCode::kValueRange;
    }
    return SdoAbortCode::kOk;
  });
  auto comm_changed = [this](std::uint16_t, std::uint8_t, WriteOrigin) { reload_communication(); };
  od_->add_written_callback(od::kCobIdSync, comm_changed);
  od_->add_written_callback(od::kCommunicationCyclePeriod, comm_changed);

  nmt_.set_state_callback([this](NmtState p, NmtState c) { on_nmt_state(p, c); });
  nmt_.set_reset_callback([this](NmtReset kind) { on_nmt_reset(kind); });

  sync_.set_sync_callback([this](const SyncEvent& e) {
    ++stats_.syncs;
    if (emcy_->active(emcy_code::kSyncLoss)) emcy_->clear(emcy_code::kSyncLoss);
    // 1. latch the synchronous RPDOs received since the previous SYNC
    pdo_.apply_sync_rpdos(e.time_us);
    // 2. the device applies its command and samples into the OD
    if (on_sync_) on_sync_(e);
    // 3. synchronous TPDOs, then event-driven ones whose data changed
    if (config_.auto_send_sync_tpdos) pdo_.send_sync_tpdos(e.time_us);
    pdo_.process(e.time_us);
  });
  sync_.set_loss_callback([this](std::uint64_t now_us, std::uint64_t last_us) {
    ++stats_.sync_losses;
    if (config_.emcy_on_sync_loss) emcy_->report(emcy_code::kSyncLoss, error_register::kCommunication);
    if (on_sync_loss_) on_sync_loss_(now_us, last_us);
  });
  hb_consumer_.set_event_callback([this](const HeartbeatEvent& e) {
    if (e.kind == HeartbeatEvent::Kind::kTimeout) {
      ++stats_.heartbeat_timeouts;
      if (config_.emcy_on_heartbeat_timeout) {
        emcy_->report(emcy_code::kHeartbeatError, error_register::kCommunication,
                      {e.node, 0, 0, 0, 0});
      }
    } else if (e.kind == HeartbeatEvent::Kind::kResumed) {
      if (!hb_consumer_.any_timed_out()) emcy_->clear(emcy_code::kHeartbeatError);
    }
    if (on_heartbeat_) on_heartbeat_(e);
  });

  reload_communication();
  update_emcy_enabled();
}

void LocalNode::reload_communication() {
  hb_producer_.set_period_ms(od_->get<std::uint16_t>(od::kProducerHeartbeatTime, 0));
  hb_consumer_.configure(consumer_entries(*od_));
  sync_.set_cob_id(od_->get<std::uint32_t>(od::kCobIdSync, 0) & 0x7FF);
  const std::uint64_t period_us = od_->get<std::uint32_t>(od::kCommunicationCyclePeriod, 0);
  sync_.set_loss_timeout_us(period_us * config_.sync_loss_periods);
}

void LocalNode::update_emcy_enabled() {
  const NmtState s = nmt_.state();
  emcy_->set_enabled(s == NmtState::kPreOperational || s == NmtState::kOperational ||
                     (s == NmtState::kStopped && config_.emcy_in_stopped));
}

void LocalNode::on_nmt_state(NmtState previous, NmtState current) {
  pdo_.set_operational(current == NmtState::kOperational);
  update_emcy_enabled();
  if (current != NmtState::kPreOperational && current != NmtState::kOperational) sdo_.reset();
  // Like CANopenNode: an NMT state change is announced by an immediate
  // heartbeat (not for the boot-up transition, which has its own message).
  if (previous != NmtState::kInitialising && current != NmtState::kInitialising &&
      hb_producer_.period_ms() != 0) {
    hb_producer_.send_now(last_t_us_, current);
  }
  if (on_state_) on_state_(previous, current);
}

void LocalNode::on_nmt_reset(NmtReset kind) {
  if (kind == NmtReset::kNode) {
    od_->reset_to_defaults();
  } else {
    od_->reset_to_defaults(0x1000, 0x1FFF);
  }
  emcy_->reset();
  sdo_.reset();
  pdo_.reload();
  sync_.reset();
  hb_consumer_.clear();
  reload_communication();
  hb_producer_.start(last_t_us_);
  if (on_reset_) on_reset_(kind);
}

void LocalNode::start(std::uint64_t t_us) {
  last_t_us_ = t_us;
  reload_communication();
  nmt_.boot();
  hb_producer_.start(t_us);
}

bool LocalNode::handle(const can::CanFrame& frame, std::uint64_t t_us) {
  last_t_us_ = t_us;
  bool consumed = false;
  try {
    const NmtState s = nmt_.state();
    if (s == NmtState::kInitialising) {
      consumed = false;
    } else if (nmt_.handle(frame)) {
      consumed = true;
    } else {
      const bool active = s == NmtState::kPreOperational || s == NmtState::kOperational;
      const std::uint32_t bad_syncs = sync_.bad_frames();
      if (active && sync_.handle(frame, t_us)) {
        consumed = true;
        if (sync_.bad_frames() != bad_syncs) {
          emcy_->report(emcy_code::kUnexpectedSyncLength, error_register::kCommunication);
        } else if (emcy_->active(emcy_code::kUnexpectedSyncLength)) {
          emcy_->clear(emcy_code::kUnexpectedSyncLength);
        }
      } else if (active && sdo_.handle(frame, t_us)) {
        consumed = true;
      } else if (active && pdo_.handle(frame, t_us)) {
        consumed = true;
      } else if (hb_consumer_.handle(frame, t_us)) {
        consumed = true;
      }
    }
  } catch (...) {
    // Kept: an NMT command runs the owner's state/reset callbacks (reset
    // node restores OD defaults, which allocates); whatever they throw must
    // not end the receive loop. Every send below is noexcept.
    consumed = true;
  }
  if (consumed) {
    ++stats_.frames_handled;
  } else {
    ++stats_.frames_ignored;
  }
  return consumed;
}

void LocalNode::process(std::uint64_t t_us) noexcept {
  last_t_us_ = t_us;
  const NmtState s = nmt_.state();
  if (s == NmtState::kInitialising) return;
  hb_producer_.process(t_us, s);
  hb_consumer_.process(t_us);
  if (s == NmtState::kPreOperational || s == NmtState::kOperational) {
    sync_.process(t_us);
    sdo_.process(t_us);
    pdo_.process(t_us);
  }
}

unsigned LocalNode::send_sync_tpdos(std::uint64_t t_us) { return pdo_.send_sync_tpdos(t_us); }

}  // namespace hil::canopen
