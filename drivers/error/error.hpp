// The one exception root of the project, in the spirit of libfranka's
// franka::Exception: every exception thrown by drivers/, plant/, hil/ and
// tools/ derives from hil::Error and carries an std::error_code saying what
// kind of failure it is. Families keep their own subclasses (CanBusError,
// SdoAbort, AtiConfigError, ...) for callers that catch by type; a caller that
// does not care catches `const hil::Error&` and reads code().
//
// Codes come from three categories:
//   hil::error_category()            "hil": the failure kinds below (Errc);
//   hil::canopen::sdo_abort_category() "canopen.sdo_abort": CiA 301 abort codes;
//   hil::can::send_category()        "can.send": why a frame was not sent.
//
//   try { master.start(); }
//   catch (const hil::Error& e) {
//     if (e.code() == hil::canopen::SdoAbortCode::kTimeout) ...
//     if (e.code() == hil::Errc::kConfig) ...
//   }
//
// Setup paths throw; cyclic paths never do (they return a status or an
// std::error_code and count failures, docs/errors.md).
#pragma once

#include <stdexcept>
#include <string>
#include <system_error>

namespace hil {

/// Kinds of failure of the project (the "hil" category). Value 0 is not
/// used (an std::error_code with value 0 means "no error").
enum class Errc : int {
  kBus = 1,         ///< CAN interface or socket failure (missing, down, socket error)
  kInvalidFrame,    ///< a CAN frame breaks an ID or length rule
  kParse,           ///< text that cannot be parsed (candump log line, script)
  kConfig,          ///< a configuration value that cannot work (range, collision, type)
  kProtocol,        ///< a peer answered something the protocol does not allow
  kTimeout,         ///< a peer did not answer in time
  kDevice,          ///< a device could not be brought up or reported a fault
  kState,           ///< an object used in a state that does not allow the call
  kIo,              ///< a file could not be read or written
  kInternal,        ///< a broken invariant of this code (a bug)
};

/// The "hil" category; message() gives a short text per Errc. Never throws.
const std::error_category& error_category() noexcept;

/// std::error_code{value, error_category()}. Never throws.
std::error_code make_error_code(Errc e) noexcept;

/// Root of every exception the project throws. what() is the full message
/// (with the offending value); code() the kind of failure.
class Error : public std::runtime_error {
 public:
  /// `code` must not be 0 (a default std::error_code); it is stored as given.
  Error(std::error_code code, const std::string& what);
  Error(std::error_code code, const char* what);

  /// The kind of failure, in one of the project's categories. Never throws.
  std::error_code code() const noexcept { return code_; }

 private:
  std::error_code code_;
};

}  // namespace hil

template <>
struct std::is_error_code_enum<hil::Errc> : std::true_type {};
