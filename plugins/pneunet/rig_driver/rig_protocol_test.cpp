#include "pneunet/rig_driver/rig_protocol.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace plexus::pneunet::rig {
namespace {

using ::testing::ElementsAre;

// Checksums below were computed outside this code (Python: reduce(xor, map(ord, payload))).

std::vector<StreamEvent> FeedAll(LineFramer& framer, std::string_view bytes) {
  std::vector<StreamEvent> events;
  framer.Feed(bytes, events);
  return events;
}

std::vector<StreamEvent> HostReceives(std::string_view bytes) {
  LineFramer framer(Receiver::kHost);
  return FeedAll(framer, bytes);
}

StreamEvent Got(std::uint64_t offset, Frame frame) {
  return ReceivedFrame{.offset = offset, .frame = frame};
}

StreamEvent Fault(FaultKind kind, std::uint64_t offset, std::uint64_t bytes, std::string message) {
  return StreamFault{.kind = kind, .offset = offset, .bytes = bytes, .message = std::move(message)};
}

// The one fault the host finds in `line`.
StreamFault OnlyFault(std::string_view line) {
  const std::vector<StreamEvent> events = HostReceives(line);
  EXPECT_EQ(events.size(), 1u) << line;
  const auto* fault = events.empty() ? nullptr : std::get_if<StreamFault>(&events[0]);
  return fault == nullptr ? StreamFault{} : *fault;
}

TEST(RigProtocol, ChecksumIsTheXorOfTheBytesBetweenDollarAndStar) {
  EXPECT_EQ(Checksum("S,7,1234,512,250"), 0x61);
  EXPECT_EQ(Checksum(""), 0x00);
}

TEST(RigProtocol, EncodesEachFrameAsOneLineWithItsChecksum) {
  EXPECT_EQ(Encode(Reading{.seq = 7, .board_ms = 1234, .adc = 512, .duty_permille = 250}),
            "$S,7,1234,512,250*61\n");
  EXPECT_EQ(Encode(Hello{.firmware = 1, .reset_cause = 2}), "$H,1,2*4B\n");
  EXPECT_EQ(Encode(DutyCommand{.seq = 3, .duty_permille = 500}), "$D,3,500*42\n");
  // The longest frame fits the limit.
  const std::string longest = Encode(Reading{
      .seq = UINT32_MAX, .board_ms = UINT32_MAX, .adc = kAdcMax, .duty_permille = kDutyFullScale});
  EXPECT_LE(longest.size() - 1, kMaxLineLength);
}

TEST(RigProtocol, ParsesAStreamOfLinesAtTheirOffsets) {
  const std::string stream = "$H,1,2*4B\n$S,1,10,500,0*66\n$S,2,20,501,0*67\n";
  EXPECT_THAT(HostReceives(stream),
              ElementsAre(Got(0, Hello{1, 2}), Got(10, Reading{1, 10, 500, 0}),
                          Got(27, Reading{2, 20, 501, 0})));
}

TEST(RigProtocol, LinesMaySpanReadsOfAnySize) {
  const std::string stream = "$S,1,10,500,0*66\r\n$S,2,20,501,0*67\n";
  LineFramer framer(Receiver::kHost);
  std::vector<StreamEvent> events;
  for (const char c : stream) framer.Feed({&c, 1}, events);
  EXPECT_THAT(events, ElementsAre(Got(0, Reading{1, 10, 500, 0}), Got(18, Reading{2, 20, 501, 0})));
  EXPECT_EQ(framer.offset(), stream.size());
}

TEST(RigProtocol, AcceptsCrLfBlankLinesAndLowercaseHex) {
  EXPECT_THAT(HostReceives("\r\n\n$H,1,2*4b\r\n"), ElementsAre(Got(3, Hello{1, 2})));
}

TEST(RigProtocol, RoundTripsEveryFrameType) {
  const Reading reading{.seq = 4000000000u, .board_ms = 99, .adc = 1023, .duty_permille = 1000};
  EXPECT_THAT(HostReceives(Encode(reading) + Encode(Hello{1, 8})),
              ElementsAre(Got(0, reading), Got(Encode(reading).size(), Hello{1, 8})));
  LineFramer board(Receiver::kBoard);
  EXPECT_THAT(FeedAll(board, Encode(DutyCommand{.seq = 9, .duty_permille = 0})),
              ElementsAre(Got(0, DutyCommand{9, 0})));
}

TEST(RigProtocol, GarbageIsReportedWithItsOffsetAndTheNextLineSurvives) {
  EXPECT_THAT(HostReceives(std::string("xy\0z", 4) + "$H,1,2*4B\n"),
              ElementsAre(Fault(FaultKind::kGarbage, 0, 4,
                                "byte 0: 4 bytes outside any line: \"xy\\x00z\""),
                          Got(4, Hello{1, 2})));
}

TEST(RigProtocol, LongGarbageIsQuotedInPartAndCountedInFull) {
  EXPECT_THAT(HostReceives("$H,1,2*4B\n" + std::string(40, 'g') + "\n"),
              ElementsAre(Got(0, Hello{1, 2}),
                          Fault(FaultKind::kGarbage, 10, 40,
                                "byte 10: 40 bytes outside any line: \"gggggggggggggggg...\"")));
}

TEST(RigProtocol, GarbageIsReportedAtTheEndOfEachFeedNotWhenMoreComes) {
  LineFramer framer(Receiver::kHost);
  EXPECT_THAT(
      FeedAll(framer, "noise"),
      ElementsAre(Fault(FaultKind::kGarbage, 0, 5, "byte 0: 5 bytes outside any line: \"noise\"")));
}

TEST(RigProtocol, ALineCutShortByANewOneIsTruncated) {
  EXPECT_THAT(HostReceives("$S,1,2$H,1,2*4B\n"),
              ElementsAre(Fault(FaultKind::kTruncated, 0, 6,
                                "byte 0: truncated line \"$S,1,2\" (a new line starts at byte 6)"),
                          Got(6, Hello{1, 2})));
}

TEST(RigProtocol, ALineLongerThanTheLimitIsTruncatedAndItsRestIsGarbage) {
  const std::string overlong = "$" + std::string(70, 'A') + "\n";
  EXPECT_THAT(HostReceives(overlong + "$H,1,2*4B\n"),
              ElementsAre(Fault(FaultKind::kTruncated, 0, 64,
                                "byte 0: line longer than 64 bytes: \"$AAAAAAAAAAAAAAA...\""),
                          Fault(FaultKind::kGarbage, 64, 7,
                                "byte 64: 7 bytes outside any line: \"AAAAAAA\""),
                          Got(72, Hello{1, 2})));
}

TEST(RigProtocol, ALineCutByTheLinkGoingAwayIsTruncatedAndOffsetsStartAgain) {
  LineFramer framer(Receiver::kHost);
  std::vector<StreamEvent> events;
  framer.Feed("$H,1,2*4B\n$S,1", events);
  framer.Restart(events);
  framer.Feed("$H,1,2*4B\n", events);
  EXPECT_THAT(events, ElementsAre(Got(0, Hello{1, 2}),
                                  Fault(FaultKind::kTruncated, 10, 4,
                                        "byte 10: truncated line \"$S,1\" (the link was lost)"),
                                  Got(0, Hello{1, 2})));
}

TEST(RigProtocol, ABadChecksumNamesTheLineAndTheChecksumItShouldHave) {
  EXPECT_EQ(
      OnlyFault("$S,1,2,3,4*00\n"),
      (StreamFault{.kind = FaultKind::kBadChecksum,
                   .offset = 0,
                   .bytes = 14,
                   .message = "byte 0: bad checksum in \"$S,1,2,3,4*00\": the line gives 57"}));
}

TEST(RigProtocol, MalformedLinesSayWhatIsWrong) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"$S,1,2,3,4\n",
       "byte 0: no checksum in \"$S,1,2,3,4\": a line ends in *HH (two hex digits)"},
      {"$S,1,2,3,4*5\n", "byte 0: checksum \"*5\" in \"$S,1,2,3,4*5\" is not * and two hex digits"},
      {"$S,1,2,3,4*5G\n",
       "byte 0: checksum \"*5G\" in \"$S,1,2,3,4*5G\" is not * and two hex digits"},
      {"$X,1*45\n", "byte 0: unknown line type \"X\" in \"$X,1*45\" (the board sends S or H)"},
      {"$D,1,2*47\n", "byte 0: unknown line type \"D\" in \"$D,1,2*47\" (the board sends S or H)"},
      {"$S,1,2,3*4F\n",
       "byte 0: \"$S,1,2,3*4F\" has 3 fields; a reading has 4: "
       "$S,<seq>,<board_ms>,<adc>,<duty_permille>*HH"},
      {"$H,1,2,3*54\n",
       "byte 0: \"$H,1,2,3*54\" has 3 fields; a hello has 2: $H,<firmware>,<reset_cause>*HH"},
      {"$S,1,2,3a,4*36\n",
       "byte 0: adc \"3a\" in \"$S,1,2,3a,4*36\" is not a whole number from 0 to 1023"},
      {"$S,1,2,1500,0*64\n",
       "byte 0: adc \"1500\" in \"$S,1,2,1500,0*64\" is not a whole number from 0 to 1023"},
      {"$S,1,2,3,1001*63\n",
       "byte 0: duty_permille \"1001\" in \"$S,1,2,3,1001*63\" is not a whole number from 0 to "
       "1000"},
  };
  for (const auto& [line, message] : cases) {
    const StreamFault fault = OnlyFault(line);
    EXPECT_EQ(fault.kind, FaultKind::kMalformed) << line;
    EXPECT_EQ(fault.message, message);
    EXPECT_EQ(fault.bytes, line.size()) << line;
  }
  LineFramer board(Receiver::kBoard);
  EXPECT_THAT(FeedAll(board, "$S,1,2,3,4*57\n"),
              ElementsAre(Fault(FaultKind::kMalformed, 0, 14,
                                "byte 0: unknown line type \"S\" in \"$S,1,2,3,4*57\" (the host "
                                "sends D)")));
}

TEST(RigProtocol, EveryByteIsInOneFrameOrOneFault) {
  const std::string stream = "junk$S,1,10,500,0*66\n$S,1,2$S,1,2,3,4*00\n\r\n$S,9\n$H,1,2*4B\n$" +
                             std::string(90, 'z') + "\n";
  const std::vector<StreamEvent> events = HostReceives(stream);
  std::uint64_t accounted = 0;
  for (const StreamEvent& event : events) {
    if (const auto* fault = std::get_if<StreamFault>(&event)) {
      accounted += fault->bytes;
    } else {
      accounted += Encode(std::get<ReceivedFrame>(event).frame).size();
    }
  }
  // All but the "\r\n" between two lines and the "\n" after the overlong line's garbage.
  EXPECT_EQ(accounted, stream.size() - 3);
  EXPECT_EQ(events.size(), 8u);
}

TEST(Divider, ConvertsTheMiddleOfEachCodeToTheSensorsResistance) {
  const Divider divider{.resistor = 47000.0, .supply = 5.0, .reference = 5.0};
  // Half the supply (code 512 spans 2.5 ... 2.5049 V): the sensor equals the resistor.
  EXPECT_NEAR(AdcToOhms(512, divider), 47000.0 * (1024.0 / 512.5 - 1.0), 1e-9);
  EXPECT_NEAR(AdcToOhms(0, divider), 47000.0 * 2047.0, 1e-6);  // open sensor: huge, finite
  EXPECT_LT(AdcToOhms(kAdcMax, divider), 50.0);                // shorted sensor
  // A 3.3 V divider read against the 5 V reference.
  const Divider low{.resistor = 10000.0, .supply = 3.3, .reference = 5.0};
  const double pin = 300.5 / 1024.0 * 5.0;
  EXPECT_NEAR(AdcToOhms(300, low), 10000.0 * (3.3 - pin) / pin, 1e-9);
  EXPECT_EQ(AdcToOhms(1000, low), 0.0);  // above the supply: no resistance left
}

TEST(Divider, OhmsToAdcInvertsEveryCode) {
  for (const Divider& divider : {Divider{}, Divider{.resistor = 10000.0, .supply = 3.3}}) {
    for (std::uint32_t code = 0; code <= kAdcMax; ++code) {
      const double ohms = AdcToOhms(code, divider);
      if (ohms == 0.0) continue;  // codes above the supply have no resistance
      EXPECT_EQ(OhmsToAdc(ohms, divider), code) << code;
    }
  }
  EXPECT_EQ(OhmsToAdc(0.0, Divider{}), kAdcMax);
}

}  // namespace
}  // namespace plexus::pneunet::rig
