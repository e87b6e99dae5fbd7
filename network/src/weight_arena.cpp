#include "vkservo/network/weight_arena.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <tuple>

#include "vkservo/core/error.hpp"
#include "vkservo/core/page_release.hpp"
#include "vkservo/network/half_float.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/runtime/transfer.hpp"

namespace vkservo::network {
namespace {
constexpr uint64_t kMaxBlockBytes = 1ull << 30;  // larger blocks gain nothing and fail on small devices
uint64_t align_up(uint64_t value, uint64_t alignment) { return (value + alignment - 1) / alignment * alignment; }
}  // namespace

WeightArena::WeightArena(runtime::Context& context, bool keep_values) : context_(context), keep_values_(keep_values) {}
WeightArena::~WeightArena() = default;

WeightArena::Handle WeightArena::add(std::string label, std::vector<float> values, bool fp16) {
  if (uploaded_) throw InputError("weight " + label + " added after the weights were uploaded");
  if (values.empty()) throw InputError("weight " + label + " is empty");
  if (fp16)
    for (size_t i = 0; i < values.size(); ++i)
      // Past fp16's largest finite value a weight would become infinite: a wrong answer, never silent.
      if (!(std::abs(values[i]) <= kHalfMax))
        throw InputError("weight " + label + "[" + std::to_string(i) + "] = " + std::to_string(values[i]) +
                         " does not fit fp16 (largest 65504): use precision fp32");
  Tensor tensor{.label = std::move(label)};
  if (!keep_values_) {
    tensor.bytes = values.size() * (fp16 ? 2 : sizeof(float));
  } else if (fp16) {
    tensor.fp16 = to_bytes(values, 2);
    tensor.bytes = tensor.fp16.size();
  } else {
    tensor.bytes = values.size() * sizeof(float);
    tensor.fp32 = std::move(values);  // no byte copy: fc6 of the full-size network is 113 MB
  }
  bytes_ += tensor.bytes;
  tensors_.push_back(std::move(tensor));
  return {tensors_.size() - 1};
}

WeightArena::Layout WeightArena::lay_out() const {
  const runtime::DeviceInfo& info = context_.info();
  const uint64_t alignment =
      std::max<uint64_t>({256, info.min_storage_buffer_offset_alignment, info.min_texel_buffer_offset_alignment});
  const uint64_t block_limit = std::min<uint64_t>(kMaxBlockBytes, info.max_memory_allocation_size);
  // Pack in order: layers' weights stay together, and a block closes when the next tensor does not fit.
  Layout layout;
  std::vector<uint64_t>& block_sizes = layout.block_sizes;
  uint64_t used = block_limit;  // forces a first block
  for (const Tensor& tensor : tensors_) {
    if (tensor.bytes > block_limit)
      throw InputError("weight " + tensor.label + " (" + std::to_string(tensor.bytes) +
                       " bytes) is larger than one device allocation may be (" + std::to_string(block_limit) +
                       " bytes); the layer must split it");
    uint64_t offset = align_up(used, alignment);
    if (offset + tensor.bytes > block_limit) {
      block_sizes.push_back(0);
      offset = 0;
    }
    layout.places.emplace_back(block_sizes.size() - 1, offset);
    used = offset + tensor.bytes;
    block_sizes.back() = used;
  }
  return layout;
}

void WeightArena::upload() {
  if (uploaded_) return;
  if (!keep_values_) throw InputError("the weights of a program planned for its report only are never uploaded");
  const Layout layout = lay_out();
  const std::vector<uint64_t>& block_sizes = layout.block_sizes;
  for (size_t i = 0; i < tensors_.size(); ++i) std::tie(tensors_[i].block, tensors_[i].offset) = layout.places[i];
  for (size_t b = 0; b < block_sizes.size(); ++b)
    blocks_.push_back(std::make_unique<runtime::Buffer>(context_, block_sizes[b], runtime::MemoryUse::device,
                                                        "weights block " + std::to_string(b)));
  for (Tensor& tensor : tensors_) {
    const std::span<const std::byte> host =
        tensor.fp32.empty() ? std::span<const std::byte>(tensor.fp16) : std::as_bytes(std::span(tensor.fp32));
    // In pieces, each piece's host pages given back once on the device: on a unified-memory
    // device the device memory is host memory, and the weights are never resident twice.
    copy_releasing(host, [&](size_t offset, std::span<const std::byte> piece) {
      runtime::upload(context_, {blocks_[tensor.block].get(), tensor.offset + offset, piece.size()}, piece);
    });
    std::vector<float>().swap(tensor.fp32);
    std::vector<std::byte>().swap(tensor.fp16);
  }
  uploaded_ = true;
}

runtime::BufferSlice WeightArena::slice(Handle handle) const {
  if (handle.index >= tensors_.size()) throw InputError("unknown weight handle");
  const Tensor& tensor = tensors_[handle.index];
  if (!uploaded_) throw InputError("weight " + tensor.label + " is used before the weights were uploaded");
  return {blocks_[tensor.block].get(), tensor.offset, tensor.bytes};
}

uint64_t WeightArena::allocated_bytes() const {
  uint64_t total = 0;
  if (!keep_values_) {
    for (uint64_t block : lay_out().block_sizes) total += block;
    return total;
  }
  for (const auto& block : blocks_) total += block->size();
  return total;
}

}  // namespace vkservo::network
