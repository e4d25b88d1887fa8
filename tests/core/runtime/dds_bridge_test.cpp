// Tests of core/src/runtime/dds_bridge: what the bridge hands to Fast DDS. Two bridges in one
// process, each with its own real participant on this test's domain.
#include "runtime/dds_bridge.h"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "plexus/msg/signals.h"
#include "plexus/type_support.h"

namespace plexus::internal {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kDomain = 176;

std::unique_ptr<DdsBridge> MakeBridge(const std::string& graph_name) {
  Result<std::unique_ptr<DdsBridge>> bridge =
      DdsBridge::Create({.domain_id = kDomain, .graph_name = graph_name});
  EXPECT_TRUE(bridge.ok()) << bridge.status().message();
  return bridge.ok() ? std::move(bridge).value() : nullptr;
}

void WriteAndExport(TopicBuffer& topic, DdsBridge& bridge, double value) {
  msg::Scalar sample;
  sample.value(value);
  topic.Write(&sample);
  bridge.Export(topic);
}

TEST(DdsBridge, WritesNothingToATopicNoReaderHasMatchedAndEverySampleOnceOneHas) {
  const TimeNs clock = 0;
  const TypeSupport& type = TypeSupportFor<msg::Scalar>();
  std::unique_ptr<DdsBridge> writer_host = MakeBridge("bridge_writer");
  ASSERT_NE(writer_host, nullptr);
  TopicBuffer written("bridge_test/value", type, 4, &clock);
  ASSERT_TRUE(writer_host->AddWriter(written, {}).ok());

  for (int i = 0; i < 5; ++i) WriteAndExport(written, *writer_host, i);
  writer_host->Flush();
  EXPECT_EQ(writer_host->samples_written(), 0u);
  EXPECT_EQ(writer_host->dropped_sent(), 0u);

  std::unique_ptr<DdsBridge> reader_host = MakeBridge("bridge_reader");
  ASSERT_NE(reader_host, nullptr);
  TopicBuffer received("bridge_test/value", type, 64, &clock);
  ASSERT_TRUE(reader_host->AddReader(received, {}).ok());
  // Discovery takes its time: write until the first sample arrives (or 30 s, a failure).
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (received.written() == 0 && Clock::now() < deadline) {
    WriteAndExport(written, *writer_host, -1.0);
    writer_host->Flush();
    reader_host->Import();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GT(received.written(), 0u) << "the reader never received a sample";

  // From here on every sample is handed to Fast DDS and arrives (reliable, in order).
  const std::uint64_t written_before = writer_host->samples_written();
  for (int i = 0; i < 10; ++i) WriteAndExport(written, *writer_host, 100 + i);
  writer_host->Flush();
  EXPECT_EQ(writer_host->samples_written(), written_before + 10);
  std::vector<double> values;
  std::uint64_t imported = received.written();
  const auto arrival_deadline = Clock::now() + std::chrono::seconds(30);
  while ((values.empty() || values.back() != 109.0) && Clock::now() < arrival_deadline) {
    if (!reader_host->Import()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    for (; imported < received.written(); ++imported) {
      const double value = static_cast<const msg::Scalar*>(received.Sample(imported + 1))->value();
      if (value >= 100.0) values.push_back(value);
    }
  }
  EXPECT_EQ(values, (std::vector<double>{100, 101, 102, 103, 104, 105, 106, 107, 108, 109}));
  EXPECT_TRUE(reader_host->losses().empty());
}

// Imports until a sample with `value` arrives (or 30 s, a failure).
bool ImportUntil(DdsBridge& bridge, const TopicBuffer& topic, double value) {
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (Clock::now() < deadline) {
    if (!bridge.Import()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (topic.written() > 0 &&
        static_cast<const msg::Scalar*>(topic.Sample(topic.written()))->value() == value) {
      return true;
    }
  }
  return false;
}

TEST(DdsBridge, CountsTheSamplesThatNeverArrivedFromTheGapsInTheWritersSequenceNumbers) {
  const TimeNs clock = 0;
  const TypeSupport& type = TypeSupportFor<msg::Scalar>();
  std::unique_ptr<DdsBridge> writer_host = MakeBridge("bridge_gap_writer");
  std::unique_ptr<DdsBridge> reader_host = MakeBridge("bridge_gap_reader");
  ASSERT_NE(writer_host, nullptr);
  ASSERT_NE(reader_host, nullptr);
  TopicBuffer written("bridge_test/gaps", type, 4, &clock);
  TopicBuffer received("bridge_test/gaps", type, 64, &clock);
  ASSERT_TRUE(writer_host->AddWriter(written, {}).ok());
  ASSERT_TRUE(reader_host->AddReader(received, {}).ok());
  // Samples written before the writer matched went to nobody: not a loss.
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (received.written() == 0 && Clock::now() < deadline) {
    WriteAndExport(written, *writer_host, -1.0);
    writer_host->Flush();
    reader_host->Import();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GT(received.written(), 0u) << "the reader never received a sample";
  WriteAndExport(written, *writer_host, 1.0);
  writer_host->Flush();
  ASSERT_TRUE(ImportUntil(*reader_host, received, 1.0));
  EXPECT_TRUE(reader_host->losses().empty());

  // Ten writes between two exports: the writer's 4-sample ring holds the last four, so six
  // sequence numbers never reach DDS (as if a lossy link had dropped them), in one gap.
  for (int i = 0; i < 10; ++i) {
    msg::Scalar sample;
    sample.value(10 + i);
    written.Write(&sample);
  }
  writer_host->Export(written);
  writer_host->Flush();
  ASSERT_TRUE(ImportUntil(*reader_host, received, 19.0));
  WriteAndExport(written, *writer_host, 20.0);  // and the count goes on from there
  writer_host->Flush();
  ASSERT_TRUE(ImportUntil(*reader_host, received, 20.0));
  // A sample numbered below the last one received came out of order.
  msg::Scalar late;
  late.header().seq(3);
  late.value(21.0);
  writer_host->WriteNow(written, &late);
  writer_host->Flush();
  ASSERT_TRUE(ImportUntil(*reader_host, received, 21.0));
  const std::vector<DdsBridge::TopicLoss> losses = reader_host->losses();
  ASSERT_EQ(losses.size(), 1u);
  EXPECT_EQ(losses[0].topic, "bridge_test/gaps");
  EXPECT_EQ(losses[0].samples, 6u);
  EXPECT_EQ(losses[0].gaps, 1u);
  EXPECT_EQ(losses[0].out_of_order, 1u);
}

}  // namespace
}  // namespace plexus::internal
