#include "drivers/can/bus_factory.hpp"

#include <charconv>
#include <map>
#include <mutex>
#include <string_view>
#include <vector>

namespace hil::can {
namespace {

constexpr const char* kForms =
    "expected IFACE[,fd][,own][,no-loopback][,no-errors][,tx-wait-ms=N], socketcan:IFACE[,...] or "
    "loopback:NAME[,own]";

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const auto pos = s.find(sep, start);
    parts.push_back(s.substr(start, pos == std::string::npos ? std::string::npos : pos - start));
    if (pos == std::string::npos) return parts;
    start = pos + 1;
  }
}

}  // namespace

BusSpec parse_bus_spec(const std::string& spec) {
  if (spec.empty()) throw CanBusError(std::string("empty CAN bus spec; ") + kForms);
  auto parts = split(spec, ',');
  BusSpec out;
  std::string head = parts.front();
  if (head.rfind("loopback:", 0) == 0) {
    out.kind = BusSpec::Kind::kLoopback;
    out.name = head.substr(9);
    if (out.name.empty())
      throw CanBusError("CAN bus spec '" + spec + "' lacks the loopback network name; " + kForms);
  } else {
    if (head.rfind("socketcan:", 0) == 0) head = head.substr(10);
    validate_interface_name(head);
    out.name = head;
  }
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::string& opt = parts[i];
    const bool loop = out.kind == BusSpec::Kind::kLoopback;
    if (opt == "own") {
      out.receive_own = true;
      out.socketcan.receive_own_messages = true;
    } else if (!loop && opt == "fd") {
      out.socketcan.fd = true;
    } else if (!loop && opt == "no-loopback") {
      out.socketcan.loopback = false;
    } else if (!loop && opt == "no-errors") {
      out.socketcan.error_mask = 0;
    } else if (!loop && opt.rfind("tx-wait-ms=", 0) == 0) {
      const std::string_view v = std::string_view(opt).substr(11);
      long ms = -1;
      const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), ms);
      if (ec != std::errc() || ptr != v.data() + v.size() || ms < 0 || v.empty())
        throw CanBusError("bad tx-wait-ms value '" + std::string(v) + "' in CAN bus spec '" + spec +
                          "' (expected milliseconds >= 0)");
      out.socketcan.transmit_wait = std::chrono::milliseconds(ms);
    } else {
      throw CanBusError("unknown option '" + opt + "' in CAN bus spec '" + spec + "'; " + kForms);
    }
  }
  return out;
}

std::shared_ptr<LoopbackNetwork> shared_loopback_network(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<LoopbackNetwork>> networks;
  std::lock_guard lock(mutex);
  auto& slot = networks[name];
  if (auto net = slot.lock()) return net;
  auto net = LoopbackNetwork::create(name);
  slot = net;
  return net;
}

std::unique_ptr<CanBus> open_bus(const BusSpec& spec) {
  if (spec.kind == BusSpec::Kind::kLoopback)
    return shared_loopback_network(spec.name)->endpoint(spec.receive_own);
  return std::make_unique<SocketCanBus>(spec.name, spec.socketcan);
}

std::unique_ptr<CanBus> open_bus(const std::string& spec) { return open_bus(parse_bus_spec(spec)); }

}  // namespace hil::can
