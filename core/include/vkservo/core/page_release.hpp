#pragma once
// Moving a large buffer (a weight of hundreds of MB) to its next home without holding it
// twice: the source is copied in pieces and each piece's whole pages are handed back to
// the system once copied, so the process's resident memory grows by one piece, not by
// the buffer. On a unified-memory device (an embedded GPU, lavapipe) device memory is
// host memory, and this is what keeps a model's load near one copy of its weights.
#include <cstddef>
#include <functional>
#include <span>

namespace vkservo {

inline constexpr size_t kReleasePieceBytes = size_t{16} << 20;

// Hands back the whole pages inside `consumed` (madvise MADV_DONTNEED on Linux; nothing
// elsewhere). The buffer stays allocated, but those pages read as zeros afterwards: call
// it only on bytes that are never read again, and free the buffer soon after.
void release_pages(std::span<const std::byte> consumed);

// Calls copy(offset, piece) for consecutive pieces of `source` of at most
// kReleasePieceBytes, releasing each piece once it is copied. `source` must not be read
// afterwards.
void copy_releasing(std::span<const std::byte> source,
                    const std::function<void(size_t offset, std::span<const std::byte> piece)>& copy);

}  // namespace vkservo
