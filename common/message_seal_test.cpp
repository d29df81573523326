// The integrity trailer (common/message_seal.hpp).
#include "common/message_seal.hpp"

#include <gtest/gtest.h>

#include <random>

namespace mbot {
namespace {

std::vector<uint8_t> body() {
  std::vector<uint8_t> b;
  for (int i = 0; i < 200; ++i) b.push_back(static_cast<uint8_t>(i * 7 + 3));
  return b;
}

TEST(MessageSeal, ASealedMessageChecksIntactAndUnsealsToItsBody) {
  const auto plain = body();
  auto m = plain;
  seal(m);
  ASSERT_EQ(m.size(), plain.size() + kSealSize);
  EXPECT_EQ(check_seal(m, plain.size()), SealCheck::kIntact);
  const auto u = unsealed(m);
  EXPECT_EQ(std::vector<uint8_t>(u.begin(), u.end()), plain);
}

TEST(MessageSeal, AMessageWithoutTrailerIsTakenAsItIs) {
  const auto plain = body();
  EXPECT_EQ(check_seal(plain, plain.size()), SealCheck::kUnsealed);
  EXPECT_EQ(unsealed(plain).size(), plain.size());
  EXPECT_EQ(check_seal(std::vector<uint8_t>{}, 0), SealCheck::kUnsealed);
}

TEST(MessageSeal, EveryChangedByteAnywhereIsCaught) {
  const auto plain = body();
  auto sealed = plain;
  seal(sealed);
  std::mt19937 rng(5);
  for (size_t at = 0; at < sealed.size(); ++at) {
    auto m = sealed;
    m[at] ^= static_cast<uint8_t>(1 + rng() % 255);
    EXPECT_EQ(check_seal(m, plain.size()), SealCheck::kBroken) << "byte " << at;
  }
  for (int trial = 0; trial < 1000; ++trial) {  // 1-4 bytes, as the fault injector changes them
    auto m = sealed;
    const int n = 1 + static_cast<int>(rng() % 4);
    for (int i = 0; i < n; ++i) m[rng() % m.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
    if (m != sealed) {
      EXPECT_EQ(check_seal(m, plain.size()), SealCheck::kBroken);
    }
  }
}

TEST(MessageSeal, StrayBytesAfterTheFieldsAreBroken) {
  auto m = body();
  seal(m);
  // a decoder that read fewer bytes than were sent (a length field changed on the way)
  EXPECT_EQ(check_seal(m, m.size() - kSealSize - 3), SealCheck::kBroken);
  EXPECT_EQ(check_seal(m, m.size() - 2), SealCheck::kBroken);
  EXPECT_EQ(check_seal(m, m.size() + 1), SealCheck::kBroken);
}

}  // namespace
}  // namespace mbot
