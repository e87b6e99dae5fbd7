#pragma once
// The whole Siamese network on the device, recorded once.
//
// Three recordings share the layers (one copy of the weights) and one activation
// buffer planned from tensor lifetimes:
//   pair     - both images as one batch of 2 through the arm (each weight read once per
//              pair), the two feature vectors side by side in one buffer (the concat is
//              free), then the head: 7 floats.
//   encode   - the reference image alone through the arm, into the reference slot.
//   estimate - the current image alone through the arm, into the other slot, then the
//              head: one arm plus the head per servo iteration.
// Inputs go through persistently mapped staging, copied to the device inside each
// recording; the 7 outputs come back the same way.
#include <array>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "vkservo/network/kernel_policy.hpp"
#include "vkservo/network/layer.hpp"
#include "vkservo/network/network_desc.hpp"
#include "vkservo/network/op_case.hpp"
#include "vkservo/network/weight_arena.hpp"
#include "vkservo/runtime/buffer.hpp"
#include "vkservo/runtime/descriptor_arena.hpp"
#include "vkservo/runtime/sequence.hpp"

namespace vkservo::network {

using PoseVector = std::array<float, 7>;  // tx, ty, tz (metres), then the quaternion as the network gave it

struct ProgramReport {
  struct Row {
    std::string name, kind;
    std::string kernel;  // the variant it runs, where the layer has several
    Shape4 output;       // in the pair recording (arm layers at batch 2)
    uint64_t weight_bytes = 0;
    size_t weight_chunks = 1;  // bindings a large dense weight was split into (device limits)
  };
  std::vector<Row> arm, head;
  Precision precision = Precision::fp32;  // how the weights are held
  uint64_t weight_bytes = 0, activation_bytes = 0, feature_bytes = 0, staging_bytes = 0;
  uint64_t unplanned_activation_bytes = 0;  // one buffer per tensor, for comparison
  uint64_t device_bytes = 0;                // everything this program holds on the device
  std::string str() const;
};

// The layer shapes of a servo iteration (the arm at batch 1, the head on one pair): what
// the kernel tuner measures and records for a network.
std::vector<OpCase> tuning_cases(const NetworkDesc& desc);

// `policy` picks the layers' kernel variants: its tuning mode says whether the device's
// tuning record (in the context's cache directory) is read, and whether layer shapes
// missing from it are measured now (kernel_tuner.hpp).
class SiameseProgram {
 public:
  SiameseProgram(runtime::Context& context, NetworkDesc desc, bool timestamps = false,
                 const KernelPolicy& policy = KernelPolicy::from_environment());
  ~SiameseProgram();

  // What the program would be on this device (each layer's variant and shapes, the memory
  // it would take), planned as the constructor plans it but without uploading a weight,
  // allocating a buffer or recording a run: `vkservo info`, at a fraction of the memory.
  static ProgramReport plan_report(runtime::Context& context, NetworkDesc desc,
                                   const KernelPolicy& policy = KernelPolicy::from_environment());

  // Images are preprocessed tensors of image_shape() (C x H x W floats each; at precision
  // fp16 they are rounded to fp16 on the way in, as the features and the pose are).
  PoseVector run_pair(std::span<const float> image_a, std::span<const float> image_b);
  void encode_reference(std::span<const float> image_a);
  bool has_reference() const { return has_reference_; }
  // Against the encoded reference; InputError before encode_reference().
  PoseVector estimate(std::span<const float> image_b);

  // For evaluations over many pairs: each image's features once, then the head alone
  // per pair. encode_features() leaves no reference encoded.
  std::vector<float> encode_features(std::span<const float> image);
  PoseVector run_head(std::span<const float> features_a, std::span<const float> features_b);
  uint64_t feature_count() const { return feature_count_; }

  Shape4 image_shape() const { return image_shape_; }
  Precision precision() const { return precision_; }
  const NetworkDesc& desc() const { return desc_; }  // without its weights
  ProgramReport report() const;
  // Where this device's tuning record is kept (empty: nowhere).
  const std::filesystem::path& tuning_file() const { return tuning_file_; }
  // Per-layer device times of the last run of each recording (with timestamps on).
  const runtime::Sequence& pair_sequence() const { return *pair_; }
  const runtime::Sequence& estimate_sequence() const { return *estimate_; }

 private:
  SiameseProgram(runtime::Context& context, NetworkDesc desc, bool timestamps, const KernelPolicy& policy,
                 bool plan_only);
  // One policy per layer (arm, then head), with the record's variants put in.
  std::vector<KernelPolicy> tuned_policies(const KernelPolicy& policy);
  void plan();
  void record_arm(runtime::Sequence& sequence, uint32_t batch, uint32_t staging_slot, uint32_t feature_slot);
  void record_head(runtime::Sequence& sequence);
  // The workspace of layer `layer` (arm, then head) in the activation buffer; none for most.
  runtime::BufferSlice workspace(const runtime::BufferSlice& arena, size_t layer) const;
  void check_image(std::span<const float> image, const char* role) const;
  PoseVector read_output() const;
  // Slot 0 of the features holds the image the head reads first.
  uint32_t slot_of_a() const { return desc_.features_b_first ? 1 : 0; }

  runtime::Context& context_;
  NetworkDesc desc_;
  Shape4 image_shape_;
  WeightArena weights_;
  std::vector<std::unique_ptr<Layer>> arm_, head_;
  std::vector<Shape4> arm_shapes_, head_shapes_;           // inputs of each layer, then the output (pair recording)
  std::vector<uint64_t> arm_offsets_, head_offsets_;       // of those tensors in the activation buffer
  std::vector<std::pair<uint64_t, uint64_t>> workspaces_;  // offset and bytes per layer, arm then head
  uint64_t feature_count_ = 0, feature_bytes_ = 0;         // one image's features
  uint64_t activation_bytes_ = 0, staging_bytes_ = 0;      // the buffers plan() sizes
  bool plan_only_ = false;                                 // planned for its report: nothing allocated
  std::unique_ptr<runtime::Buffer> activations_, features_, staging_in_, staging_out_;
  std::unique_ptr<runtime::DescriptorArena> descriptors_;
  std::unique_ptr<runtime::Sequence> pair_, encode_, estimate_, head_only_;
  bool has_reference_ = false;
  Precision precision_;
  uint32_t element_;  // bytes of one activation value (2 at precision fp16)
  std::filesystem::path tuning_file_;
};

}  // namespace vkservo::network
