// core/page_release.hpp: a large buffer copied in pieces, each piece's pages given back.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <numeric>
#include <vector>

#include "vkservo/core/page_release.hpp"

namespace vkservo {
namespace {

TEST(PageRelease, EveryByteIsCopiedOnceInPiecesAndTheSourcePagesAreGivenBack) {
  // Over two pieces and an odd tail, from a buffer large enough that malloc maps it.
  const size_t bytes = 2 * kReleasePieceBytes + 12345;
  std::vector<uint32_t> source(bytes / 4 + 1);
  std::iota(source.begin(), source.end(), 7u);
  const std::vector<uint32_t> expected = source;
  std::vector<std::byte> copy(bytes);
  size_t next = 0, pieces = 0;
  copy_releasing(std::as_bytes(std::span(source)).first(bytes), [&](size_t offset, std::span<const std::byte> piece) {
    EXPECT_EQ(offset, next);  // consecutive, no gap and no overlap
    EXPECT_LE(piece.size(), kReleasePieceBytes);
    std::memcpy(copy.data() + offset, piece.data(), piece.size());
    next += piece.size();
    ++pieces;
  });
  EXPECT_EQ(next, bytes);
  EXPECT_EQ(pieces, 3u);
  EXPECT_EQ(std::memcmp(copy.data(), expected.data(), bytes), 0);
#if defined(__linux__)
  // The middle of the first piece is a whole page inside it: handed back, it reads as zeros.
  EXPECT_EQ(source[kReleasePieceBytes / 8], 0u) << "the copied pages were not released";
#endif
  // Past the copied range nothing is touched.
  EXPECT_EQ(source.back(), expected.back());
}

}  // namespace
}  // namespace vkservo
