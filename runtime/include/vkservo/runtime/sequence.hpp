#pragma once
// A recorded sequence of dispatches and copies, replayed as often as needed.
//
// Commands are collected first, each with the buffer ranges it reads and writes; finish()
// records them once into one command buffer, inserting a barrier only where a command
// touches a range an earlier one wrote (read-after-write, write-after-write) or writes a
// range an earlier one read (write-after-read) since the last barrier. run() submits it
// and waits on a fence. With timestamps on, each command is bracketed by queries so the
// device time of every layer can be read back.
#include <vulkan/vulkan_core.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vkservo/runtime/buffer.hpp"
#include "vkservo/runtime/push_constants.hpp"

namespace vkservo::runtime {

class Context;
class ComputePipeline;
struct DeviceInfo;

struct CommandTiming {
  std::string label;
  double milliseconds = 0;
};

// Workgroup counts for one invocation per element over `count` elements: x first, then
// rows of y when x would pass maxComputeWorkGroupCount[0] (see linear_index.glsl).
std::array<uint32_t, 3> linear_grid(uint64_t count, uint32_t local_size, const DeviceInfo& info);
uint32_t ceil_div(uint64_t value, uint64_t divisor);

class Sequence {
 public:
  explicit Sequence(Context& context, bool timestamps = false);
  ~Sequence();
  Sequence(const Sequence&) = delete;
  Sequence& operator=(const Sequence&) = delete;

  // `push` is copied. Throws InputError when a group count passes the device's limit.
  void dispatch(const ComputePipeline& pipeline, VkDescriptorSet set, std::span<const std::byte> push,
                std::array<uint32_t, 3> groups, std::vector<BufferSlice> reads, std::vector<BufferSlice> writes,
                std::string label);
  void dispatch(const ComputePipeline& pipeline, VkDescriptorSet set, const PushConstants& push,
                std::array<uint32_t, 3> groups, std::vector<BufferSlice> reads, std::vector<BufferSlice> writes,
                std::string label) {
    dispatch(pipeline, set, push.bytes(), groups, std::move(reads), std::move(writes), std::move(label));
  }
  void copy(BufferSlice from, BufferSlice to, std::string label);

  // Records the command buffer; no command may be added afterwards.
  void finish();
  // Submits the recorded commands and waits for them (finishing first if needed).
  void run();

  bool finished() const { return commands_ != VK_NULL_HANDLE; }
  size_t command_count() const { return steps_.size(); }
  size_t barrier_count() const { return barriers_; }
  // The shader of each dispatch, in order (copies are left out): which kernel a layer chose.
  std::vector<std::string_view> dispatched_shaders() const;
  // Per-command device times of the last run; empty without timestamps.
  std::vector<CommandTiming> timings() const;
  // Device time from the first command's start to the last one's end; 0 without timestamps.
  double total_milliseconds() const;
  bool timestamps() const { return timestamps_; }

 private:
  struct Step {
    const ComputePipeline* pipeline = nullptr;  // null: a copy
    VkDescriptorSet set = VK_NULL_HANDLE;
    std::vector<std::byte> push;
    std::array<uint32_t, 3> groups{};
    std::vector<BufferSlice> reads, writes;
    std::string label;
  };
  void record(VkCommandBuffer commands);
  std::vector<uint64_t> read_queries() const;

  Context& context_;
  bool timestamps_;
  std::vector<Step> steps_;
  VkCommandBuffer commands_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  VkQueryPool queries_ = VK_NULL_HANDLE;
  size_t barriers_ = 0;
  bool has_run_ = false;
};

}  // namespace vkservo::runtime
