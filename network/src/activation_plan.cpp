#include "vkservo/network/activation_plan.hpp"

#include <algorithm>
#include <numeric>

namespace vkservo::network {

ActivationPlan plan_activations(const std::vector<TensorLifetime>& tensors, uint64_t alignment) {
  auto align = [alignment](uint64_t v) { return (v + alignment - 1) / alignment * alignment; };
  std::vector<size_t> order(tensors.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return tensors[a].bytes > tensors[b].bytes; });

  ActivationPlan plan;
  plan.offsets.assign(tensors.size(), 0);
  std::vector<size_t> placed;
  for (size_t index : order) {
    const TensorLifetime& t = tensors[index];
    // Byte ranges of placed tensors alive at the same time, by offset.
    std::vector<std::pair<uint64_t, uint64_t>> busy;
    for (size_t other : placed) {
      const TensorLifetime& o = tensors[other];
      if (o.first <= t.last && t.first <= o.last) busy.push_back({plan.offsets[other], plan.offsets[other] + o.bytes});
    }
    std::sort(busy.begin(), busy.end());
    uint64_t offset = 0;
    for (const auto& [begin, end] : busy) {
      if (offset + t.bytes <= begin) break;  // fits in the gap before this range
      offset = std::max(offset, align(end));
    }
    plan.offsets[index] = offset;
    plan.total_bytes = std::max(plan.total_bytes, offset + t.bytes);
    placed.push_back(index);
  }
  plan.total_bytes = align(std::max<uint64_t>(plan.total_bytes, 1));
  return plan;
}

}  // namespace vkservo::network
