#include "drivers/error/error.hpp"

namespace hil {

namespace {

class HilCategory final : public std::error_category {
 public:
  const char* name() const noexcept override { return "hil"; }
  std::string message(int value) const override {
    switch (static_cast<Errc>(value)) {
      case Errc::kBus: return "CAN bus failure";
      case Errc::kInvalidFrame: return "invalid CAN frame";
      case Errc::kParse: return "parse error";
      case Errc::kConfig: return "invalid configuration";
      case Errc::kProtocol: return "protocol violation by a peer";
      case Errc::kTimeout: return "no answer in time";
      case Errc::kDevice: return "device failure";
      case Errc::kState: return "call not allowed in this state";
      case Errc::kIo: return "file input/output failure";
      case Errc::kInternal: return "internal error";
    }
    return "unknown hil error " + std::to_string(value);
  }
};

}  // namespace

const std::error_category& error_category() noexcept {
  static const HilCategory category;
  return category;
}

std::error_code make_error_code(Errc e) noexcept { return {static_cast<int>(e), error_category()}; }

Error::Error(std::error_code code, const std::string& what) : std::runtime_error(what), code_(code) {}

Error::Error(std::error_code code, const char* what) : std::runtime_error(what), code_(code) {}

}  // namespace hil
