#include "hand/valve_terminal/valve_protocol.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

namespace plexus::hand::valve {
namespace {

using ::testing::HasSubstr;

Datagram ASetpoint() {
  Setpoint setpoint{.mode = Mode::kPressure};
  for (std::size_t i = 0; i < kChannels; ++i) setpoint.pressure_pa[i] = 1.0e5F + 1000.0F * i;
  return {.seq = 7, .message = setpoint};
}

TEST(ValveProtocol, EveryMessageEncodesToItsSizeAndDecodesBack) {
  Config config;
  config.min_pa.fill(101325.0F);
  config.max_pa.fill(301325.0F);
  config.slew_pa_per_s.fill(4.0e6F);
  State state{.seq_echo = 7,
              .config_seq = 3,
              .terminal_time_us = 1ULL << 40,
              .status = kStatusWatchdogTripped | kStatusClamped,
              .mode = Mode::kSafe,
              .supply_pa = 5.0e5F,
              .exhaust_pa = 1.0e5F};
  state.measured_pa.fill(1.2e5F);
  state.active_pa.fill(1.1e5F);
  for (const auto& [datagram, size] :
       {std::pair{ASetpoint(), kSetpointSize},
        std::pair{Datagram{.seq = 3, .message = config}, kConfigSize},
        std::pair{Datagram{.seq = 0xFFFFFFFFU, .message = state}, kStateSize}}) {
    const std::string bytes = Encode(datagram);
    EXPECT_EQ(bytes.size(), size);
    const Decoded decoded = Decode(bytes);
    ASSERT_TRUE(decoded.ok) << decoded.error.message;
    EXPECT_EQ(decoded.datagram, datagram);
  }
  EXPECT_EQ(kSetpointSize, 60u);
  EXPECT_EQ(kConfigSize, 156u);
  EXPECT_EQ(kStateSize, 132u);
}

TEST(ValveProtocol, TheHeaderIsMagicVersionTypeAndSeqLittleEndian) {
  const std::string bytes = Encode(ASetpoint());
  EXPECT_EQ(bytes.substr(0, 8), std::string("PT\x01\x01\x07\x00\x00\x00", 8));
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[8]), 1);   // PRESSURE
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[9]), 12);  // n
}

// Each refusal names the byte at fault and its field.
TEST(ValveProtocol, EachMalformedDatagramNamesItsOffsetAndField) {
  const std::string good = Encode(ASetpoint());
  const auto with = [&](std::size_t at, char value) {
    std::string bytes = good;
    bytes[at] = value;
    return Decode(bytes);
  };
  struct Case {
    Decoded decoded;
    ErrorKind kind;
    std::size_t offset;
    const char* text;
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Setpoint not_finite{.mode = Mode::kPressure};
  not_finite.pressure_pa[3] = nan;
  const Case cases[] = {
      {Decode(good.substr(0, 5)), ErrorKind::kShort, 5,
       "byte 5 (header): the datagram ends after 5"},
      {with(0, 'X'), ErrorKind::kBadMagic, 0, "byte 0 (magic): 0x5854, not 'P' 'T' (0x5054)"},
      {with(2, 2), ErrorKind::kBadVersion, 2,
       "byte 2 (version): version 2, this end speaks PTP version 1"},
      {with(3, 9), ErrorKind::kBadType, 3, "valid: 0x01 SETPOINT, 0x02 CONFIG, 0x03 STATE"},
      {Decode(good + "x"), ErrorKind::kBadLength, 60,
       "byte 60 (length): SETPOINT is 60 bytes, this datagram 61"},
      {Decode(good.substr(0, 40)), ErrorKind::kBadLength, 40,
       "SETPOINT is 60 bytes, this datagram 40"},
      {with(8, 5), ErrorKind::kBadValue, 8, "byte 8 (mode): 5, valid: 0 (SAFE), 1 (PRESSURE)"},
      {with(9, 11), ErrorKind::kBadValue, 9, "byte 9 (n): 11 channels, this version has 12"},
      {with(10, 1), ErrorKind::kBadValue, 10, "byte 10 (flags): 0x01, reserved"},
      {Decode(Encode({.seq = 1, .message = not_finite})), ErrorKind::kBadValue, 24,
       "byte 24 (setpoint[3]): nan is not an absolute pressure"},
  };
  for (const Case& c : cases) {
    EXPECT_FALSE(c.decoded.ok) << c.text;
    EXPECT_EQ(c.decoded.error.kind, c.kind) << c.decoded.error.message;
    EXPECT_EQ(c.decoded.error.offset, c.offset) << c.decoded.error.message;
    EXPECT_THAT(c.decoded.error.message, HasSubstr(c.text));
  }
}

TEST(ValveProtocol, ConfigRefusesAZeroWatchdogMinAboveMaxAndANonPositiveSlew) {
  Config config;
  config.watchdog_ms = 0;
  config.min_pa.fill(2.0e5F);
  config.max_pa.fill(3.0e5F);
  config.slew_pa_per_s.fill(1.0F);
  EXPECT_THAT(Decode(Encode({.seq = 1, .message = config})).error.message,
              HasSubstr("byte 10 (watchdog_ms): 0 ms, must be >= 1"));
  config.watchdog_ms = 100;
  config.max_pa[2] = 1.0e5F;
  EXPECT_THAT(Decode(Encode({.seq = 1, .message = config})).error.message,
              HasSubstr("byte 68 (p_max): channel 2: p_max below p_min"));
  config.max_pa[2] = 3.0e5F;
  config.slew_pa_per_s[11] = 0.0F;
  EXPECT_THAT(Decode(Encode({.seq = 1, .message = config})).error.message,
              HasSubstr("byte 152 (slew): channel 11: the slew limit must be > 0"));
}

TEST(ValveProtocol, StateRefusesUndefinedStatusBitsAndANegativeSupply) {
  State state{.status = 0x0100};
  EXPECT_THAT(Decode(Encode({.seq = 1, .message = state})).error.message,
              HasSubstr("byte 24 (status): bits 0x0100 are not defined in version 1"));
  state = State{.exhaust_pa = -1.0F};
  EXPECT_THAT(Decode(Encode({.seq = 1, .message = state})).error.message,
              HasSubstr("byte 32 (p_exhaust): -1 is not an absolute pressure"));
}

TEST(ValveProtocol, GaugeAndAbsoluteDifferByTheAtmosphere) {
  EXPECT_FLOAT_EQ(ToAbsolute(1.0e5, kStandardAtmospherePa), 201325.0F);
  EXPECT_DOUBLE_EQ(ToGauge(201325.0F, kStandardAtmospherePa), 1.0e5);
}

}  // namespace
}  // namespace plexus::hand::valve
