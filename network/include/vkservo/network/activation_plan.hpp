#pragma once
// Offsets of a program's intermediate tensors in one activation buffer, planned from
// their lifetimes: two tensors share bytes only if they are never alive at once.
#include <cstdint>
#include <vector>

namespace vkservo::network {

struct TensorLifetime {
  uint64_t bytes = 0;
  uint32_t first = 0, last = 0;  // steps that produce it and last read it (inclusive)
};

struct ActivationPlan {
  std::vector<uint64_t> offsets;  // one per tensor, each a multiple of the alignment
  uint64_t total_bytes = 0;
};

// Greedy best-offset placement, largest tensors first (as TFLite's arena planner).
ActivationPlan plan_activations(const std::vector<TensorLifetime>& tensors, uint64_t alignment);

}  // namespace vkservo::network
