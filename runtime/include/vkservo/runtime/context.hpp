#pragma once
// A Vulkan instance, the chosen device, its compute queue and everything shared by the
// objects made from it (pipeline cache, command pool, pipelines). No global state: the
// caller creates a Context and keeps it alive longer than anything made from it.
#include <vulkan/vulkan_core.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vkservo/runtime/device_info.hpp"
#include "vkservo/runtime/device_limits.hpp"

namespace vkservo::runtime {

class ComputePipeline;
struct PipelineDesc;
class PipelineCache;

struct ContextOptions {
  // Turn on VK_LAYER_KHRONOS_validation (with synchronisation validation) and a debug
  // messenger. Defaults to VKSERVO_VALIDATION=1 in the environment.
  bool validation = false;
  // Called for every validation warning or error; without it they go to stderr.
  std::function<void(const std::string&)> on_validation_message;
  // Index or name substring; defaults to VKSERVO_DEVICE.
  std::optional<std::string> device;
  // Where the pipeline cache is kept; empty = do not persist. Defaults to
  // VKSERVO_CACHE_DIR, else $XDG_CACHE_HOME/vkservo, else ~/.cache/vkservo.
  std::filesystem::path pipeline_cache_dir;
  // Run the device as if it reported lower limits (device_limits.hpp): how vkservo
  // adapts to a smaller device (weights split over bindings, texel buffers split, smaller
  // workgroups, no subgroups) is tested here. Defaults to VKSERVO_LIMITS (and
  // VKSERVO_SUBGROUP_KERNELS=0, which means subgroup=none).
  DeviceLimits limits;
  // Map device-local memory that is also host-visible (unified memory, lavapipe) so
  // uploads and downloads skip the staging copy. Off: always stage (as discrete GPUs do).
  bool map_device_memory = true;
  // How long a submission may run before it is reported as hung, and how long the
  // context's destructor then waits for that work before it leaks the device's objects
  // rather than free memory the device may still be using. Defaults to
  // VKSERVO_FENCE_TIMEOUT_MS (1 to 86400000), else 120 s.
  std::chrono::milliseconds fence_timeout{std::chrono::seconds(120)};
  // For tests: asked before vkQueueSubmit and after vkWaitForFences with the call's name;
  // a result other than VK_SUCCESS is taken as that call's (a submit is then not made).
  std::function<VkResult(const char* call)> inject_fault;

  // The defaults above, read from the environment.
  static ContextOptions from_environment();
};

class Context {
 public:
  explicit Context(ContextOptions options = ContextOptions::from_environment());
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical_device() const { return info_.handle; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return info_.compute_queue_family; }
  VkCommandPool command_pool() const { return command_pool_; }
  const ContextOptions& options() const { return options_; }

  // The chosen device; max_storage_buffer_range already lowered and subgroup_broadcast
  // cleared if the options say so.
  const DeviceInfo& info() const { return info_; }
  const std::vector<DeviceInfo>& all_devices() const { return devices_; }

  // Pipelines are made once per description and live as long as the context.
  const ComputePipeline& pipeline(const PipelineDesc& desc);
  PipelineCache& pipeline_cache() { return *pipeline_cache_; }

  // Like vkservo::check, and a VK_ERROR_DEVICE_LOST marks the context lost.
  void check(VkResult result, const char* call);
  // Throws DeviceError if the device was lost: later calls fail instead of hanging.
  void ensure_usable() const;
  bool lost() const { return lost_; }

  // Submits one command buffer and waits for it (bounded by fence_timeout).
  void submit_and_wait(VkCommandBuffer commands, VkFence fence);

  // Destroys a device object now, or, while work that timed out may still be using the
  // device's objects, keeps `destroy` until that work is done (run at the latest by
  // ~Context, which leaks them if the work outlives its bounded wait).
  void retire(std::function<void()> destroy);
  // Whether work that timed out is still running on the device.
  bool work_in_flight();

  // Memory held by this context's buffers now, and the most held at once (what a
  // program costs on the device: weights, activations, staging).
  uint64_t allocated_bytes() const { return allocated_; }
  uint64_t peak_allocated_bytes() const { return peak_allocated_; }
  void track_allocation(int64_t delta);

  // Validation messages seen so far (always 0 without validation).
  size_t validation_message_count() const { return validation_messages_; }
  void report_validation_message(const std::string& message);

 private:
  void create_instance();
  void create_device();
  void release();  // destroys what was made; safe on a half-built context

  ContextOptions options_;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  std::vector<DeviceInfo> devices_;
  DeviceInfo info_;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkCommandPool command_pool_ = VK_NULL_HANDLE;
  std::unique_ptr<PipelineCache> pipeline_cache_;
  std::map<std::string, std::unique_ptr<ComputePipeline>> pipelines_;
  std::atomic<size_t> validation_messages_{0};
  std::mutex validation_mutex_;
  bool lost_ = false;
  // The fence of a submission that timed out, until it signals, and the objects whose
  // destruction waits for it.
  VkFence hung_fence_ = VK_NULL_HANDLE;
  std::vector<std::function<void()>> retired_;
  std::mutex retired_mutex_;
  std::atomic<uint64_t> allocated_{0}, peak_allocated_{0};
};

}  // namespace vkservo::runtime
