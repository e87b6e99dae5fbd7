#pragma once
// All weights of a network in device memory, uploaded once through staging. Tensors are
// collected on the host first, then packed into as few blocks as the device's
// maxMemoryAllocationSize allows, each tensor aligned for binding. A tensor is held as
// fp32 or rounded to fp16 (round to nearest even; --precision fp16-weights).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vkservo/runtime/buffer.hpp"

namespace vkservo::runtime {
class Context;
}

namespace vkservo::network {

class WeightArena {
 public:
  struct Handle {
    size_t index = SIZE_MAX;
  };

  // `keep_values` false: an arena that only sizes its tensors (a program planned for its
  // report, never run): add() checks and counts them and drops the values; upload() refuses.
  explicit WeightArena(runtime::Context& context, bool keep_values = true);
  ~WeightArena();

  // Keeps `values` on the host (as fp16 when `fp16`) until upload().
  Handle add(std::string label, std::vector<float> values, bool fp16 = false);
  // Allocates the blocks, copies every tensor and frees the host copies.
  void upload();
  bool uploaded() const { return uploaded_; }

  // Where a tensor lies after upload(); InputError before.
  runtime::BufferSlice slice(Handle handle) const;
  uint64_t bytes() const { return bytes_; }  // sum of tensor sizes
  size_t tensor_count() const { return tensors_.size(); }
  size_t block_count() const { return blocks_.size(); }
  // What the blocks take (or would take, for a sizing arena), alignment included.
  uint64_t allocated_bytes() const;

 private:
  struct Layout {
    std::vector<uint64_t> block_sizes;
    std::vector<std::pair<size_t, uint64_t>> places;  // each tensor's block and offset
  };
  Layout lay_out() const;
  struct Tensor {
    std::string label;
    std::vector<float> fp32;      // the host copy until upload(): as given ...
    std::vector<std::byte> fp16;  // ... or rounded to fp16
    uint64_t bytes = 0;
    size_t block = 0;
    uint64_t offset = 0;
  };
  runtime::Context& context_;
  std::vector<Tensor> tensors_;
  std::vector<std::unique_ptr<runtime::Buffer>> blocks_;
  uint64_t bytes_ = 0;
  bool keep_values_ = true;
  bool uploaded_ = false;
};

}  // namespace vkservo::network
