#pragma once
// Moving bytes between host and device buffers. Mapped buffers (host-visible memory,
// or device memory on unified-memory devices) are copied directly; others go through a
// bounded staging buffer, so uploading 800 MB of weights needs at most 64 MiB more.
#include <cstddef>
#include <span>

#include "vkservo/runtime/buffer.hpp"

namespace vkservo::runtime {

class Context;

inline constexpr uint64_t kStagingChunkBytes = 64ull << 20;

// Both wait until the copy is complete. Throw InputError if the sizes differ.
void upload(Context& context, BufferSlice destination, std::span<const std::byte> data);
void download(Context& context, BufferSlice source, std::span<std::byte> data);

template <class T>
void upload(Context& context, BufferSlice destination, std::span<const T> values) {
  upload(context, destination, std::as_bytes(values));
}
template <class T>
void download(Context& context, BufferSlice source, std::span<T> values) {
  download(context, source, std::as_writable_bytes(values));
}

}  // namespace vkservo::runtime
