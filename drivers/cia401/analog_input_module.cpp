#include "drivers/cia401/analog_input_module.hpp"

#include "drivers/canopen/emcy.hpp"

namespace hil::cia401 {

using canopen::NmtState;

namespace {

canopen::LocalNodeConfig node_config(const AnalogInputParameters& p) {
  canopen::LocalNodeConfig c;
  c.node_id = p.node_id;
  c.auto_send_sync_tpdos = true;
  return c;
}

}  // namespace

AnalogInputModule::AnalogInputModule(can::CanBus& bus, const AnalogInputParameters& params,
                                     AdcConfig adc)
    : adc_(adc),
      node_(std::make_unique<canopen::LocalNode>(bus, make_analog_input_object_dictionary(params),
                                                 node_config(params))) {
  canopen::ObjectDictionary& od = node_->od();
  // A limit written over SDO applies at once (the converter runs on).
  for (const std::uint16_t index : {obj::kUpperLimit, obj::kLowerLimit}) {
    od.add_written_callback(index, [this](std::uint16_t, std::uint8_t, canopen::WriteOrigin) {
      evaluate_over_range();
    });
  }
  // NMT reset restores the OD defaults and forgets the active EMCY; the
  // inputs themselves are still there.
  node_->set_reset_callback([this](canopen::NmtReset) {
    over_range_mask_ = 0;
    store_codes();
  });
  // EMCY may go out only in Pre-operational / Operational: (re)check on entry.
  node_->set_state_callback([this](NmtState, NmtState) { evaluate_over_range(); });
}

void AnalogInputModule::start(std::uint64_t t_us) {
  std::lock_guard lock(mutex_);
  node_->start(t_us);
}

bool AnalogInputModule::handle(const can::CanFrame& frame, std::uint64_t t_us) {
  std::lock_guard lock(mutex_);
  return node_->handle(frame, t_us);
}

void AnalogInputModule::process(std::uint64_t t_us) {
  std::lock_guard lock(mutex_);
  node_->process(t_us);
}

void AnalogInputModule::set_inputs(const ChannelVolts& volts) {
  std::lock_guard lock(mutex_);
  for (std::size_t k = 0; k < kChannelCount; ++k) codes_[k] = adc_.code(volts[k]);
  store_codes();
  evaluate_over_range();
}

void AnalogInputModule::set_input_codes(const ChannelCodes& codes) {
  std::lock_guard lock(mutex_);
  for (std::size_t k = 0; k < kChannelCount; ++k) {
    codes_[k] = code_from_object_value(object_value_from_code(codes[k]));  // clamp to 12 bits
  }
  store_codes();
  evaluate_over_range();
}

void AnalogInputModule::store_codes() {
  canopen::ObjectDictionary& od = node_->od();
  for (std::size_t k = 0; k < kChannelCount; ++k) {
    od.put<std::int16_t>(obj::kReadAnalogInput16, static_cast<std::uint8_t>(k + 1),
                         object_value_from_code(codes_[k]));
  }
}

void AnalogInputModule::evaluate_over_range() {
  const canopen::ObjectDictionary& od = node_->od();
  std::uint8_t mask = 0;
  for (std::uint8_t ch = 1; ch <= kChannelCount; ++ch) {
    const std::int32_t v = od.get<std::int16_t>(obj::kReadAnalogInput16, ch);
    if (v >= od.get<std::int32_t>(obj::kUpperLimit, ch) ||
        v <= od.get<std::int32_t>(obj::kLowerLimit, ch)) {
      mask = static_cast<std::uint8_t>(mask | (1u << (ch - 1)));
    }
  }
  over_range_mask_ = mask;
  canopen::EmcyProducer& emcy = node_->emcy();
  const bool active = emcy.active(kEmcyInputOverRange);
  if (mask != 0 && !active && emcy.enabled()) {
    emcy.report(kEmcyInputOverRange, canopen::error_register::kVoltage, {mask, 0, 0, 0, 0});
  } else if (mask == 0 && active) {
    emcy.clear(kEmcyInputOverRange);
  }
}

ChannelCodes AnalogInputModule::codes() const {
  std::lock_guard lock(mutex_);
  return codes_;
}

std::uint8_t AnalogInputModule::over_range_mask() const {
  std::lock_guard lock(mutex_);
  return over_range_mask_;
}

NmtState AnalogInputModule::nmt_state() const {
  std::lock_guard lock(mutex_);
  return node_->state();
}

canopen::NodeId AnalogInputModule::node_id() const { return node_->node_id(); }

}  // namespace hil::cia401
