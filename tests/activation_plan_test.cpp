#include <gtest/gtest.h>

#include <random>

#include "vkservo/network/activation_plan.hpp"

namespace vkservo::network {
namespace {

TEST(ActivationPlan, AChainPingPongsBetweenTwoRegions) {
  // A chain: tensor i lives over steps [i, i+1]; at most two are alive at once.
  std::vector<TensorLifetime> chain;
  const uint64_t sizes[] = {1000, 3000, 2000, 500, 2500, 100};
  for (uint32_t i = 0; i < 6; ++i) chain.push_back({sizes[i], i, i + 1});
  const ActivationPlan plan = plan_activations(chain, 256);
  uint64_t worst_pair = 0;
  for (int i = 0; i + 1 < 6; ++i) worst_pair = std::max(worst_pair, sizes[i] + sizes[i + 1]);
  EXPECT_LE(plan.total_bytes, worst_pair + 2 * 256);
  uint64_t sum = 0;
  for (uint64_t s : sizes) sum += s;
  EXPECT_LT(plan.total_bytes, sum);
}

TEST(ActivationPlan, TensorsAliveTogetherNeverShareBytes) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<TensorLifetime> tensors(1 + rng() % 12);
    for (auto& t : tensors) {
      t.bytes = 1 + rng() % 5000;
      t.first = rng() % 10;
      t.last = t.first + rng() % 4;
    }
    const ActivationPlan plan = plan_activations(tensors, 64);
    for (size_t i = 0; i < tensors.size(); ++i) {
      EXPECT_EQ(plan.offsets[i] % 64, 0u);
      EXPECT_LE(plan.offsets[i] + tensors[i].bytes, plan.total_bytes);
      for (size_t j = i + 1; j < tensors.size(); ++j) {
        const bool alive_together = tensors[i].first <= tensors[j].last && tensors[j].first <= tensors[i].last;
        const bool share = plan.offsets[i] < plan.offsets[j] + tensors[j].bytes &&
                           plan.offsets[j] < plan.offsets[i] + tensors[i].bytes;
        EXPECT_FALSE(alive_together && share) << "trial " << trial << ": tensors " << i << " and " << j;
      }
    }
  }
}

}  // namespace
}  // namespace vkservo::network
