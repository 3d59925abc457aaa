// hil::Error and the std::error_code categories: abort codes carry the CiA
// 301 numbers and texts, codes compare by category and value, conditions
// are equivalent across categories, and every exception class of the
// project is caught as hil::Error with the code its thrower gave.
#include "drivers/error/error.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "drivers/ati/ati_error.hpp"
#include "drivers/can/can_bus.hpp"
#include "drivers/can/candump_format.hpp"
#include "drivers/canopen/object_dictionary.hpp"
#include "drivers/canopen/sdo_abort.hpp"
#include "drivers/cia402/cia402_master.hpp"
#include "drivers/cia402/scaling.hpp"
#include "plant/plant_error.hpp"
#include "tools/can-decode/cell_bus.hpp"

namespace hil {
namespace {

using canopen::SdoAbortCode;

TEST(SdoAbortCategory, ValueIsTheSpecNumberAndMessageTheSpecText) {
  // CiA 301 Table 22, copied from the spec, not from to_string().
  struct Case {
    SdoAbortCode code;
    int number;
    const char* text;
  };
  const std::vector<Case> cases = {
      {SdoAbortCode::kToggleBit, 0x05030000, "toggle bit not alternated"},
      {SdoAbortCode::kTimeout, 0x05040000, "SDO protocol timed out"},
      {SdoAbortCode::kReadOnly, 0x06010002, "attempt to write a read only object"},
      {SdoAbortCode::kObjectDoesNotExist, 0x06020000, "object does not exist in the object dictionary"},
      {SdoAbortCode::kSubindexDoesNotExist, 0x06090011, "sub-index does not exist"},
      {SdoAbortCode::kNoData, 0x08000024, "no data available"},
  };
  for (const Case& c : cases) {
    const std::error_code ec = c.code;  // implicit: is_error_code_enum
    EXPECT_EQ(ec.value(), c.number);
    EXPECT_EQ(&ec.category(), &canopen::sdo_abort_category());
    EXPECT_EQ(ec.message(), c.text);
  }
  EXPECT_STREQ(canopen::sdo_abort_category().name(), "canopen.sdo_abort");
  EXPECT_EQ(canopen::sdo_abort_category().message(0x01020304), "unknown abort code");
}

TEST(SdoAbortCategory, OkIsNoError) {
  const std::error_code ec = SdoAbortCode::kOk;
  EXPECT_FALSE(ec);
  EXPECT_TRUE(std::error_code(SdoAbortCode::kGeneralError));
}

TEST(SdoAbortCategory, CodesCompareByCategoryAndValue) {
  const std::error_code read_only = SdoAbortCode::kReadOnly;
  EXPECT_EQ(read_only, SdoAbortCode::kReadOnly);
  EXPECT_NE(read_only, SdoAbortCode::kWriteOnly);
  // Same small value in another category is another error.
  const std::error_code bus = Errc::kBus;
  EXPECT_NE(std::error_code(1, canopen::sdo_abort_category()), bus);
  EXPECT_NE(read_only, std::error_code(0x06010002, std::generic_category()));
}

TEST(SdoAbortCategory, TimeoutIsEquivalentToTheHilTimeoutCondition) {
  const std::error_condition timeout = make_error_code(Errc::kTimeout).default_error_condition();
  EXPECT_TRUE(std::error_code(SdoAbortCode::kTimeout) == timeout);
  EXPECT_FALSE(std::error_code(SdoAbortCode::kReadOnly) == timeout);
  EXPECT_TRUE(std::error_code(Errc::kTimeout) == timeout);
}

TEST(SdoAbortCategory, ToSdoAbortCodeKeepsSdoCodesAndMapsOthersToGeneralError) {
  EXPECT_EQ(canopen::to_sdo_abort_code(SdoAbortCode::kValueTooHigh), SdoAbortCode::kValueTooHigh);
  EXPECT_EQ(canopen::to_sdo_abort_code(Errc::kConfig), SdoAbortCode::kGeneralError);
  EXPECT_EQ(canopen::to_sdo_abort_code({}), SdoAbortCode::kOk);
}

TEST(HilCategory, NamesEveryKind) {
  EXPECT_STREQ(error_category().name(), "hil");
  for (int v = static_cast<int>(Errc::kBus); v <= static_cast<int>(Errc::kInternal); ++v) {
    const std::string text = error_category().message(v);
    EXPECT_FALSE(text.empty());
    EXPECT_EQ(text.find("unknown"), std::string::npos) << v;
  }
  EXPECT_NE(error_category().message(999).find("unknown"), std::string::npos);
}

TEST(SendCategory, MapsToThePortableErrnoConditions) {
  using can::SendErrc;
  EXPECT_STREQ(can::send_category().name(), "can.send");
  EXPECT_TRUE(std::error_code(SendErrc::kQueueFull) == std::errc::no_buffer_space);
  EXPECT_TRUE(std::error_code(SendErrc::kInterfaceDown) == std::errc::network_down);
  EXPECT_TRUE(std::error_code(SendErrc::kInterfaceGone) == std::errc::no_such_device);
  EXPECT_TRUE(std::error_code(SendErrc::kInvalidFrame) == std::errc::invalid_argument);
  EXPECT_FALSE(std::error_code(SendErrc::kQueueFull) == std::errc::network_down);
  // An errno from the kernel meets the same condition.
  EXPECT_TRUE(std::error_code(ENETDOWN, std::system_category()) == std::errc::network_down);
}

TEST(SendCounters, CountsSentAndFailedAndKeepsTheLastFailure) {
  can::SendCounters c;
  EXPECT_FALSE(c.record({}));
  EXPECT_EQ(c.record(can::SendErrc::kQueueFull), can::SendErrc::kQueueFull);
  EXPECT_FALSE(c.record({}));
  EXPECT_EQ(c.record(can::SendErrc::kInterfaceDown), can::SendErrc::kInterfaceDown);
  EXPECT_EQ(c.sent, 2u);
  EXPECT_EQ(c.failed, 2u);
  EXPECT_EQ(c.last_error, can::SendErrc::kInterfaceDown);  // a later success does not clear it
}

TEST(Error, CarriesItsCodeAndMessage) {
  const Error e(Errc::kConfig, "gain -1 is negative");
  EXPECT_EQ(e.code(), Errc::kConfig);
  EXPECT_STREQ(e.what(), "gain -1 is negative");
  const std::runtime_error& as_std = e;  // still a std::runtime_error for old callers
  EXPECT_STREQ(as_std.what(), "gain -1 is negative");
}

TEST(Error, SdoAbortCarriesTheAbortCodeInTheSdoCategory) {
  try {
    throw canopen::SdoAbort(2, 0x6071, 0, SdoAbortCode::kValueRange, "SDO download");
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), SdoAbortCode::kValueRange);
    EXPECT_EQ(e.code().value(), 0x06090030);
    EXPECT_NE(std::string(e.what()).find("0x06090030"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0x6071:00"), std::string::npos) << e.what();
    const auto* abort = dynamic_cast<const canopen::SdoAbort*>(&e);
    ASSERT_NE(abort, nullptr);
    EXPECT_EQ(abort->abort_code(), SdoAbortCode::kValueRange);
    EXPECT_EQ(abort->node(), 2);
    return;
  }
  FAIL() << "SdoAbort was not caught as hil::Error";
}

// Each family, thrown as its own type, is caught as hil::Error and keeps the
// kind its thrower (or the class default) gave.
TEST(Error, EveryExceptionOfTheProjectIsCaughtAsHilError) {
  struct Case {
    const char* name;
    std::function<void()> thrower;
    std::error_code expected;
  };
  const std::vector<Case> cases = {
      {"CanBusError", [] { throw can::CanBusError("vcan9 missing"); }, Errc::kBus},
      {"CanBusError(send)", [] { throw can::CanBusError("down", can::SendErrc::kInterfaceDown); },
       can::SendErrc::kInterfaceDown},
      {"CanFrameError", [] { can::CanFrame::classic(0x100, {1, 2, 3, 4, 5, 6, 7, 8, 9}); }, Errc::kInvalidFrame},
      {"CandumpParseError", [] { can::parse_compact("not a frame"); }, Errc::kParse},
      {"CanopenError", [] { canopen::validate_node_id(0); }, Errc::kConfig},
      {"OdError", [] { throw canopen::OdError("duplicate 0x1000"); }, Errc::kConfig},
      {"SdoAbort", [] { throw canopen::SdoAbort(1, 0x1000, 0, SdoAbortCode::kTimeout); },
       SdoAbortCode::kTimeout},
      {"DriveError", [] { throw cia402::DriveError(2, std::nullopt, "no statusword"); }, Errc::kDevice},
      {"ScalingError", [] {
         cia402::DriveScaling s;
         s.rated_torque_mnm = 0;
         s.validate();
       }, Errc::kConfig},
      {"AtiError", [] { throw ati::AtiError("not started"); }, Errc::kProtocol},
      {"AtiConfigError", [] { throw ati::AtiConfigError("base 0x80"); }, Errc::kConfig},
      {"AtiStartupError", [] { throw ati::AtiStartupError("no answer", Errc::kTimeout); }, Errc::kTimeout},
      {"PlantError", [] { throw plant::PlantError("ODE"); }, Errc::kInternal},
      {"PlantConfigError", [] { throw plant::PlantConfigError("plant.step_s"); }, Errc::kConfig},
      {"DecodeConfigError", [] { throw tools::DecodeConfigError("nodes"); }, Errc::kConfig},
  };
  for (const Case& c : cases) {
    try {
      c.thrower();
      ADD_FAILURE() << c.name << " did not throw";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), c.expected) << c.name << ": " << e.code().message();
    } catch (...) {
      ADD_FAILURE() << c.name << " is not a hil::Error";
    }
  }
}

}  // namespace
}  // namespace hil
