#include "drivers/canopen/sdo_client.hpp"

#include <algorithm>

namespace hil::canopen {

SdoClient::SdoClient(can::CanBus& bus, NodeId server_node, std::chrono::milliseconds timeout,
                     FrameSink other_frames)
    : bus_(bus), node_(server_node), timeout_(timeout), sink_(std::move(other_frames)) {
  validate_node_id(server_node, "SDO server node ID");
  set_timeout(timeout);
}

void SdoClient::set_timeout(std::chrono::milliseconds timeout) {
  if (timeout.count() <= 0) {
    throw CanopenError("SDO client timeout must be positive, got " +
                       std::to_string(timeout.count()) + " ms");
  }
  timeout_ = timeout;
}

void SdoClient::throw_length(std::uint16_t index, std::uint8_t sub, std::size_t got,
                             std::size_t want) const {
  throw SdoAbort(node_, index, sub, SdoAbortCode::kLengthMismatch,
                 "SDO upload (" + std::to_string(got) + " bytes received, " +
                     std::to_string(want) + " expected)");
}

void SdoClient::send_abort(std::uint16_t index, std::uint8_t sub, SdoAbortCode code) noexcept {
  can::CanFrame frame;  // node ID checked (1..127) in the constructor
  frame.id = cob::sdo_rx(node_);
  frame.length = 8;
  frame.data[0] = 0x80;
  frame.data[1] = static_cast<std::uint8_t>(index);
  frame.data[2] = static_cast<std::uint8_t>(index >> 8);
  frame.data[3] = sub;
  put_le<std::uint32_t>(frame.data.data() + 4, static_cast<std::uint32_t>(code));
  // Best effort: the transfer has already failed and throws SdoAbort next; a
  // lost abort only means the server times the transfer out itself.
  (void)bus_.try_send(frame);
}

can::CanFrame SdoClient::transact(const std::uint8_t (&request)[8], std::uint16_t index,
                                  std::uint8_t sub, const char* what) {
  bus_.send(can::CanFrame::classic(cob::sdo_rx(node_), {request, 8}));
  const auto deadline = std::chrono::steady_clock::now() + timeout_;
  for (;;) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) break;
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
    std::optional<can::ReceivedFrame> rf = bus_.receive_frame(std::max(left, std::chrono::microseconds(1)));
    if (!rf) continue;
    const can::CanFrame& f = rf->frame;
    if (f.id == cob::sdo_tx(node_) && !f.extended && !f.rtr && f.length == 8) {
      if ((f.data[0] >> 5) == 4) {  // abort from the server
        throw SdoAbort(node_, index, sub,
                       static_cast<SdoAbortCode>(get_le<std::uint32_t>(f.data.data() + 4)), what);
      }
      return f;
    }
    if (sink_) sink_(*rf);
  }
  send_abort(index, sub, SdoAbortCode::kTimeout);
  throw SdoAbort(node_, index, sub, SdoAbortCode::kTimeout,
                 std::string(what) + " (no response within " + std::to_string(timeout_.count()) +
                     " ms)");
}

std::vector<std::uint8_t> SdoClient::upload(std::uint16_t index, std::uint8_t sub) {
  const std::uint8_t lo = static_cast<std::uint8_t>(index), hi = static_cast<std::uint8_t>(index >> 8);
  const std::uint8_t init[8] = {0x40, lo, hi, sub, 0, 0, 0, 0};
  const can::CanFrame r = transact(init, index, sub, "SDO upload");
  auto fail = [&](SdoAbortCode code, const char* what) {
    send_abort(index, sub, code);
    throw SdoAbort(node_, index, sub, code, what);
  };
  if ((r.data[0] >> 5) != 2 || r.data[1] != lo || r.data[2] != hi || r.data[3] != sub) {
    fail(SdoAbortCode::kCommandSpecifier, "SDO upload (unexpected reply to initiate upload)");
  }
  const bool expedited = (r.data[0] >> 1) & 1;
  const bool size_indicated = r.data[0] & 1;
  if (expedited) {
    const std::size_t size = size_indicated ? 4 - ((r.data[0] >> 2) & 3) : 4;
    return {r.data.begin() + 4, r.data.begin() + 4 + static_cast<std::ptrdiff_t>(size)};
  }
  std::optional<std::size_t> expected;
  if (size_indicated) expected = get_le<std::uint32_t>(r.data.data() + 4);
  std::vector<std::uint8_t> out;
  std::uint8_t toggle = 0;
  for (;;) {
    const std::uint8_t req[8] = {static_cast<std::uint8_t>(0x60 | (toggle << 4)), 0, 0, 0, 0, 0, 0, 0};
    const can::CanFrame s = transact(req, index, sub, "SDO upload segment");
    if ((s.data[0] >> 5) != 0) fail(SdoAbortCode::kCommandSpecifier, "SDO upload segment (unexpected reply)");
    if (((s.data[0] >> 4) & 1) != toggle) fail(SdoAbortCode::kToggleBit, "SDO upload segment");
    const std::size_t len = 7 - ((s.data[0] >> 1) & 7);
    out.insert(out.end(), s.data.begin() + 1, s.data.begin() + 1 + static_cast<std::ptrdiff_t>(len));
    if (expected && out.size() > *expected) fail(SdoAbortCode::kLengthMismatch, "SDO upload (more data than indicated)");
    if (s.data[0] & 1) break;
    if (out.size() > 65536) fail(SdoAbortCode::kOutOfMemory, "SDO upload (too long)");
    toggle ^= 1;
  }
  if (expected && out.size() != *expected) {
    throw SdoAbort(node_, index, sub, SdoAbortCode::kLengthMismatch,
                   "SDO upload (size indicated " + std::to_string(*expected) + ", received " +
                       std::to_string(out.size()) + ")");
  }
  return out;
}

void SdoClient::download(std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> data) {
  const std::uint8_t lo = static_cast<std::uint8_t>(index), hi = static_cast<std::uint8_t>(index >> 8);
  auto fail = [&](SdoAbortCode code, const char* what) {
    send_abort(index, sub, code);
    throw SdoAbort(node_, index, sub, code, what);
  };
  if (!data.empty() && data.size() <= 4) {
    std::uint8_t req[8] = {static_cast<std::uint8_t>(0x23 | ((4 - data.size()) << 2)), lo, hi, sub,
                           0, 0, 0, 0};
    std::copy(data.begin(), data.end(), req + 4);
    const can::CanFrame r = transact(req, index, sub, "SDO download");
    if (r.data[0] != 0x60 || r.data[1] != lo || r.data[2] != hi || r.data[3] != sub) {
      fail(SdoAbortCode::kCommandSpecifier, "SDO download (unexpected reply)");
    }
    return;
  }
  std::uint8_t init[8] = {0x21, lo, hi, sub, 0, 0, 0, 0};
  put_le<std::uint32_t>(init + 4, static_cast<std::uint32_t>(data.size()));
  const can::CanFrame r = transact(init, index, sub, "SDO download");
  if (r.data[0] != 0x60 || r.data[1] != lo || r.data[2] != hi || r.data[3] != sub) {
    fail(SdoAbortCode::kCommandSpecifier, "SDO download (unexpected reply)");
  }
  std::size_t offset = 0;
  std::uint8_t toggle = 0;
  do {
    const std::size_t len = std::min<std::size_t>(7, data.size() - offset);
    const bool last = offset + len >= data.size();
    std::uint8_t seg[8] = {static_cast<std::uint8_t>((toggle << 4) | ((7 - len) << 1) | (last ? 1 : 0)),
                           0, 0, 0, 0, 0, 0, 0};
    std::copy(data.begin() + static_cast<std::ptrdiff_t>(offset),
              data.begin() + static_cast<std::ptrdiff_t>(offset + len), seg + 1);
    const can::CanFrame a = transact(seg, index, sub, "SDO download segment");
    if ((a.data[0] >> 5) != 1) fail(SdoAbortCode::kCommandSpecifier, "SDO download segment (unexpected reply)");
    if (((a.data[0] >> 4) & 1) != toggle) fail(SdoAbortCode::kToggleBit, "SDO download segment");
    offset += len;
    toggle ^= 1;
  } while (offset < data.size());
}

std::string SdoClient::read_string(std::uint16_t index, std::uint8_t sub) {
  const std::vector<std::uint8_t> b = upload(index, sub);
  std::string s(b.begin(), b.end());
  // VISIBLE_STRING may be padded with NULs.
  const auto nul = s.find('\0');
  if (nul != std::string::npos) s.resize(nul);
  return s;
}

void SdoClient::write_string(std::uint16_t index, std::uint8_t sub, const std::string& value) {
  download(index, sub, {reinterpret_cast<const std::uint8_t*>(value.data()), value.size()});
}

}  // namespace hil::canopen
