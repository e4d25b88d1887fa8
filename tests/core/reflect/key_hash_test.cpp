#include "reflect/key_hash.h"

#include <fastrtps/utils/md5.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "plexus/msg/diagnostics.h"
#include "reflect/cdr_decoder.h"
#include "reflect_test/reflect_test.h"
#include "reflect_test_util.h"

namespace plexus::reflect {
namespace {

using eprosima::fastcdr::Cdr;
using testing::LinkedType;
using testing::SerializeAsPubSubType;

// What fastddsgen's PubSubType::getKey computes for a generated sample (the code the host's
// bridge runs for its own types: runtime/dds_bridge.cpp).
template <typename T>
std::array<std::uint8_t, 16> GeneratedKeyHash(const T& sample, bool force_md5) {
  std::vector<char> buffer(T::getKeyMaxCdrSerializedSize() + 16, 0);
  eprosima::fastcdr::FastBuffer fast_buffer(buffer.data(), buffer.size());
  Cdr cdr(fast_buffer, Cdr::BIG_ENDIANNESS);
  sample.serializeKey(cdr);
  std::array<std::uint8_t, 16> hash{};
  if (force_md5 || T::getKeyMaxCdrSerializedSize() > 16) {
    MD5 md5;
    md5.init();
    md5.update(reinterpret_cast<unsigned char*>(buffer.data()),
               static_cast<unsigned int>(cdr.getSerializedDataLength()));
    md5.finalize();
    std::copy(md5.digest, md5.digest + 16, hash.begin());
  } else {
    std::copy(buffer.begin(), buffer.begin() + 16, hash.begin());
  }
  return hash;
}

template <typename T>
Value Decoded(const Type& type, const T& sample) {
  Result<Value> value = DecodeSample(type, SerializeAsPubSubType(sample));
  EXPECT_TRUE(value.ok()) << value.message();
  return value.ok() ? *value : Value{};
}

TEST(KeyHash, IsTheMd5OfTheGeneratedKeyForALongKey) {
  const Type& type = LinkedType("plexus::msg::ComponentDiagnostics");
  plexus::msg::ComponentDiagnostics sample;
  sample.host("robot-7");
  sample.component_name("controller");
  sample.component_type("std/Pid");  // not a key: must not count
  sample.step_count(42);
  EXPECT_TRUE(IsKeyed(type));
  EXPECT_EQ(MaxKeySerializedSize(type),
            plexus::msg::ComponentDiagnostics::getKeyMaxCdrSerializedSize());
  auto hash = KeyHash(type, Decoded(type, sample), false);
  ASSERT_TRUE(hash.ok()) << hash.message();
  EXPECT_EQ(*hash, GeneratedKeyHash(sample, false));

  plexus::msg::ComponentDiagnostics other = sample;
  other.component_name("plant");
  EXPECT_NE(*KeyHash(type, Decoded(type, other), false), *hash);
  other = sample;
  other.component_type("std/Gain");
  EXPECT_EQ(*KeyHash(type, Decoded(type, other), false), *hash);
}

TEST(KeyHash, IsTheKeyItselfForAShortKeyInABaseStruct) {
  const Type& type = LinkedType("reflect_test::Everything");
  reflect_test::Everything sample;
  sample.id(-123456);
  sample.i64(99);
  EXPECT_EQ(MaxKeySerializedSize(type), reflect_test::Everything::getKeyMaxCdrSerializedSize());
  for (bool force_md5 : {false, true}) {
    auto hash = KeyHash(type, Decoded(type, sample), force_md5);
    ASSERT_TRUE(hash.ok()) << hash.message();
    EXPECT_EQ(*hash, GeneratedKeyHash(sample, force_md5)) << "force_md5 " << force_md5;
  }
}

TEST(KeyHash, AnUnkeyedTypeIsNotKeyedAndAWrongShapeIsAnError) {
  EXPECT_FALSE(IsKeyed(LinkedType("plexus::msg::Scalar")));
  const Type& type = LinkedType("plexus::msg::ComponentDiagnostics");
  auto hash = KeyHash(type, Value{std::int64_t{3}}, false);
  ASSERT_FALSE(hash.ok());
  EXPECT_THAT(hash.message(), ::testing::HasSubstr("must be a struct"));
}

}  // namespace
}  // namespace plexus::reflect
