#include "vkservo/core/page_release.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace vkservo {

void release_pages(std::span<const std::byte> consumed) {
#if defined(__linux__)
  static const uintptr_t page = static_cast<uintptr_t>(::sysconf(_SC_PAGESIZE));
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(consumed.data()) + page - 1) / page * page;
  const uintptr_t end = (reinterpret_cast<uintptr_t>(consumed.data()) + consumed.size()) / page * page;
  // Only pages wholly inside the range: the allocator's headers and neighbours are never touched.
  // Advice, not a requirement: a refusal leaves the pages resident, which is only slower to free.
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_DONTNEED);
#else
  (void)consumed;
#endif
}

void copy_releasing(std::span<const std::byte> source,
                    const std::function<void(size_t offset, std::span<const std::byte> piece)>& copy) {
  for (size_t offset = 0; offset < source.size(); offset += kReleasePieceBytes) {
    const std::span<const std::byte> piece =
        source.subspan(offset, std::min(kReleasePieceBytes, source.size() - offset));
    copy(offset, piece);
    release_pages(piece);
  }
}

}  // namespace vkservo
