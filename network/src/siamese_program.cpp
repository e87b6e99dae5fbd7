#include "vkservo/network/siamese_program.hpp"

#include <cstring>
#include <iomanip>
#include <iterator>
#include <sstream>

#include "vkservo/core/error.hpp"
#include "vkservo/network/activation_plan.hpp"
#include "vkservo/network/dense_chain_layer.hpp"
#include "vkservo/network/dense_layer.hpp"
#include "vkservo/network/half_float.hpp"
#include "vkservo/network/kernel_tuner.hpp"
#include "vkservo/network/layer_checks.hpp"
#include "vkservo/network/layer_factory.hpp"
#include "vkservo/network/lrn_maxpool_layer.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/runtime/transfer.hpp"

namespace vkservo::network {
namespace {

Shape4 with_batch(Shape4 shape, uint32_t batch) {
  shape.n = batch;
  return shape;
}

}  // namespace

SiameseProgram::SiameseProgram(runtime::Context& context, NetworkDesc desc, bool timestamps, const KernelPolicy& policy)
    : SiameseProgram(context, std::move(desc), timestamps, policy, false) {}

ProgramReport SiameseProgram::plan_report(runtime::Context& context, NetworkDesc desc, const KernelPolicy& policy) {
  return SiameseProgram(context, std::move(desc), false, policy, true).report();
}

SiameseProgram::SiameseProgram(runtime::Context& context, NetworkDesc desc, bool timestamps, const KernelPolicy& policy,
                               bool plan_only)
    : context_(context),
      desc_(std::move(desc)),
      image_shape_(desc_.image_shape(1)),
      weights_(context, /*keep_values=*/!plan_only),
      plan_only_(plan_only),
      precision_(policy.precision),
      element_(activation_element_bytes(policy.precision)) {
  // The whole network is checked before any layer is tuned, made or uploaded.
  check_network(desc_);
  std::vector<KernelPolicy> policies = tuned_policies(policy);
  size_t next_policy = 0;
  // Each layer is made knowing its largest input (the arm's at batch 2), for the device's
  // texel-view limits.
  arm_shapes_ = {with_batch(image_shape_, 2)};
  const bool fuse_windows = policy.fuse_layers && policy.window == WindowKernel::automatic;
  for (size_t i = 0; i < desc_.arm.size(); ++i) {
    policies[next_policy].input = arm_shapes_.back();
    const auto* lrn = std::get_if<LrnParams>(&desc_.arm[i].params);
    const auto* pool = i + 1 < desc_.arm.size() ? std::get_if<MaxPool2dParams>(&desc_.arm[i + 1].params) : nullptr;
    if (fuse_windows && lrn && pool &&
        LrnMaxPoolLayer::fusable(*pool, context_.info(), precision_, arm_shapes_.back())) {
      // One pass for the pair: the LRN's full-size output is never written.
      arm_.push_back(std::make_unique<LrnMaxPoolLayer>(context_, desc_.arm[i].name + "+" + desc_.arm[i + 1].name, *lrn,
                                                       *pool, arm_shapes_.back(), precision_));
      next_policy += 2;
      ++i;
    } else {
      arm_.push_back(make_layer(context_, weights_, std::move(desc_.arm[i]), policies[next_policy++]));
    }
    arm_shapes_.push_back(arm_.back()->output_shape(arm_shapes_.back()));
  }
  feature_count_ = arm_shapes_.back().features();
  feature_bytes_ = feature_count_ * element_;
  head_shapes_ = {{1, static_cast<uint32_t>(2 * arm_shapes_.back().features()), 1, 1}};
  // The tail of small dense layers as one dispatch where it can be (a dispatch costs more than they compute).
  const size_t chain = policy.fuse_layers && policy.dense == DenseKernel::automatic
                           ? DenseChainLayer::dense_chain_start(desc_.head, 1, context_.info(), precision_)
                           : desc_.head.size();
  for (size_t j = 0; j < desc_.head.size(); ++j) {
    if (j == chain) {
      std::vector<LayerDesc> tail(std::make_move_iterator(desc_.head.begin() + static_cast<std::ptrdiff_t>(j)),
                                  std::make_move_iterator(desc_.head.end()));
      head_.push_back(std::make_unique<DenseChainLayer>(context_, weights_, std::move(tail), precision_));
      head_shapes_.push_back(head_.back()->output_shape(head_shapes_.back()));
      break;
    }
    policies[next_policy].input = head_shapes_.back();
    head_.push_back(make_layer(context_, weights_, std::move(desc_.head[j]), policies[next_policy++]));
    head_shapes_.push_back(head_.back()->output_shape(head_shapes_.back()));
  }
  if (head_shapes_.back().features() != 7)
    throw ModelError("network '" + desc_.architecture + "': the head ends in " + head_shapes_.back().str() +
                     "; a pose needs 7 values (translation and quaternion)");
  plan();
  if (plan_only_) return;
  weights_.upload();

  uint32_t sets = 0, buffers = 0;
  for (const auto& layer : arm_) sets += 3 * layer->descriptor_sets(), buffers += 3 * layer->descriptor_buffers();
  for (const auto& layer : head_) sets += 3 * layer->descriptor_sets(), buffers += 3 * layer->descriptor_buffers();
  descriptors_ = std::make_unique<runtime::DescriptorArena>(context_, sets, buffers);

  pair_ = std::make_unique<runtime::Sequence>(context_, timestamps);
  record_arm(*pair_, 2, 0, 0);
  record_head(*pair_);
  encode_ = std::make_unique<runtime::Sequence>(context_, timestamps);
  record_arm(*encode_, 1, 0, slot_of_a());
  estimate_ = std::make_unique<runtime::Sequence>(context_, timestamps);
  record_arm(*estimate_, 1, 0, 1 - slot_of_a());
  record_head(*estimate_);
  head_only_ = std::make_unique<runtime::Sequence>(context_, timestamps);
  record_head(*head_only_);
  for (auto* sequence : {pair_.get(), encode_.get(), estimate_.get(), head_only_.get()}) sequence->finish();
}

SiameseProgram::~SiameseProgram() = default;

std::vector<OpCase> tuning_cases(const NetworkDesc& desc) {
  // The shapes a servo iteration runs: the arm at batch 1, the head on one pair.
  std::vector<OpCase> ops;
  Shape4 shape = desc.image_shape(1);
  for (const LayerDesc& layer : desc.arm) {
    ops.push_back({layer.name, shape, layer.params});
    shape = output_shape(layer.params, shape);
  }
  shape = {1, static_cast<uint32_t>(2 * shape.features()), 1, 1};
  for (const LayerDesc& layer : desc.head) {
    ops.push_back({layer.name, shape, layer.params});
    shape = output_shape(layer.params, shape);
  }
  return ops;
}

std::vector<KernelPolicy> SiameseProgram::tuned_policies(const KernelPolicy& policy) {
  const std::vector<OpCase> ops = tuning_cases(desc_);
  if (policy.tuning == Tuning::off) return std::vector<KernelPolicy>(ops.size(), policy);
  KernelTuner tuner(context_, context_.options().pipeline_cache_dir);
  tuning_file_ = tuner.file();
  if (policy.tuning == Tuning::measure) {
    std::vector<const OpCase*> missing;
    for (const OpCase& op : ops)
      if (KernelTuner::tunable(op, context_.info()) && !tuner.recorded(op)) missing.push_back(&op);
    for (size_t i = 0; i < missing.size(); ++i) {
      if (policy.on_tuning_progress) policy.on_tuning_progress(i, missing.size(), missing[i]->name);
      tuner.measure(*missing[i]);
    }
    if (!missing.empty() && policy.on_tuning_progress) policy.on_tuning_progress(missing.size(), missing.size(), "");
    tuner.save();
  }
  std::vector<KernelPolicy> policies;
  for (const OpCase& op : ops) policies.push_back(tuner.apply(op, policy));
  return policies;
}

void SiameseProgram::plan() {
  // Steps: 0 copies the images in, 1..K run the arm, K+1..K+M the head, K+M+1 copies out.
  // Arm tensor i (its input, then the intermediates) lives over [i, i+1]; tensor K is
  // where a single arm run lands when its feature slot cannot be bound directly.
  // A layer's workspace (at batch 2, the largest it is recorded at) lives for its own step.
  const uint32_t k = static_cast<uint32_t>(arm_.size());
  const uint32_t m = static_cast<uint32_t>(head_.size());
  std::vector<TensorLifetime> tensors;
  for (uint32_t i = 0; i < k; ++i) tensors.push_back({arm_shapes_[i].bytes(element_), i, i + 1});
  tensors.push_back({feature_bytes_, k, k + 1});
  for (uint32_t j = 1; j <= m; ++j) tensors.push_back({head_shapes_[j].bytes(element_), k + j, k + j + 1});
  for (uint32_t i = 0; i < k; ++i) tensors.push_back({arm_[i]->workspace_bytes(arm_shapes_[i]), i + 1, i + 1});
  for (uint32_t j = 0; j < m; ++j)
    tensors.push_back({head_[j]->workspace_bytes(head_shapes_[j]), k + 1 + j, k + 1 + j});
  const uint64_t alignment = std::max<uint64_t>(
      {256, context_.info().min_storage_buffer_offset_alignment, context_.info().min_texel_buffer_offset_alignment});
  const ActivationPlan plan = plan_activations(tensors, alignment);
  arm_offsets_.assign(plan.offsets.begin(), plan.offsets.begin() + k + 1);
  head_offsets_ = {0};  // the head's input is the features buffer
  head_offsets_.insert(head_offsets_.end(), plan.offsets.begin() + k + 1, plan.offsets.begin() + k + 1 + m);
  for (uint32_t i = 0; i < k + m; ++i) {
    const TensorLifetime& workspace = tensors[k + 1 + m + i];
    workspaces_.push_back({plan.offsets[k + 1 + m + i], workspace.bytes});
  }

  activation_bytes_ = plan.total_bytes;
  staging_bytes_ = 2 * image_shape_.bytes(element_) + head_shapes_.back().bytes(element_);
  if (plan_only_) return;
  using runtime::MemoryUse;
  activations_ = std::make_unique<runtime::Buffer>(context_, plan.total_bytes, MemoryUse::device, "activations");
  features_ = std::make_unique<runtime::Buffer>(context_, 2 * feature_bytes_, MemoryUse::device, "features");
  staging_in_ =
      std::make_unique<runtime::Buffer>(context_, 2 * image_shape_.bytes(element_), MemoryUse::upload, "images in");
  staging_out_ =
      std::make_unique<runtime::Buffer>(context_, head_shapes_.back().bytes(element_), MemoryUse::readback, "pose out");
}

runtime::BufferSlice SiameseProgram::workspace(const runtime::BufferSlice& arena, size_t layer) const {
  const auto [offset, bytes] = workspaces_[layer];
  return bytes == 0 ? runtime::BufferSlice{} : arena.sub(offset, bytes);
}

void SiameseProgram::record_arm(runtime::Sequence& sequence, uint32_t batch, uint32_t staging_slot,
                                uint32_t feature_slot) {
  const uint64_t image_bytes = image_shape_.bytes(element_);
  const runtime::BufferSlice arena = runtime::BufferSlice::whole(*activations_);
  sequence.copy(runtime::BufferSlice::whole(*staging_in_).sub(staging_slot * image_bytes, batch * image_bytes),
                arena.sub(arm_offsets_[0], batch * image_bytes), "images in");
  const uint64_t slot_offset = feature_slot * feature_bytes_;
  const bool direct = batch == 2 || slot_offset % context_.info().min_storage_buffer_offset_alignment == 0;
  const runtime::BufferSlice features = runtime::BufferSlice::whole(*features_);
  for (size_t i = 0; i < arm_.size(); ++i) {
    const Shape4 in = with_batch(arm_shapes_[i], batch), out = with_batch(arm_shapes_[i + 1], batch);
    // The last layer writes the feature slot itself where it can be bound (the planned
    // tensor K holds one image's features only, so it is not sliced at batch 2).
    const runtime::BufferSlice destination = i + 1 == arm_.size() && direct
                                                 ? features.sub(slot_offset, out.bytes(element_))
                                                 : arena.sub(arm_offsets_[i + 1], out.bytes(element_));
    arm_[i]->record(sequence, *descriptors_, {arena.sub(arm_offsets_[i], in.bytes(element_)), in, element_},
                    {destination, out, element_}, workspace(arena, i));
  }
  if (!direct)  // the slot's offset is not a legal binding offset on this device: copy instead
    sequence.copy(arena.sub(arm_offsets_.back(), feature_bytes_), features.sub(slot_offset, feature_bytes_),
                  "features to slot");
}

void SiameseProgram::record_head(runtime::Sequence& sequence) {
  const runtime::BufferSlice arena = runtime::BufferSlice::whole(*activations_);
  for (size_t j = 0; j < head_.size(); ++j) {
    const Shape4 in = head_shapes_[j], out = head_shapes_[j + 1];
    const runtime::BufferSlice source =
        j == 0 ? runtime::BufferSlice::whole(*features_) : arena.sub(head_offsets_[j], in.bytes(element_));
    head_[j]->record(sequence, *descriptors_, {source, in, element_},
                     {arena.sub(head_offsets_[j + 1], out.bytes(element_)), out, element_},
                     workspace(arena, arm_.size() + j));
  }
  sequence.copy(arena.sub(head_offsets_.back(), head_shapes_.back().bytes(element_)),
                runtime::BufferSlice::whole(*staging_out_), "pose out");
}

void SiameseProgram::check_image(std::span<const float> image, const char* role) const {
  if (image.size() != image_shape_.elements())
    throw InputError(std::string(role) + " has " + std::to_string(image.size()) + " values; the network '" +
                     desc_.architecture + "' takes " + image_shape_.str() + " = " +
                     std::to_string(image_shape_.elements()));
}

PoseVector SiameseProgram::read_output() const {
  PoseVector pose{};
  load_values(staging_out_->mapped(), pose, element_);
  return pose;
}

PoseVector SiameseProgram::run_pair(std::span<const float> image_a, std::span<const float> image_b) {
  check_image(image_a, "image A");
  check_image(image_b, "image B");
  const uint64_t bytes = image_shape_.bytes(element_);
  store_values(image_a, staging_in_->mapped() + slot_of_a() * bytes, element_);
  store_values(image_b, staging_in_->mapped() + (1 - slot_of_a()) * bytes, element_);
  pair_->run();
  return read_output();
}

void SiameseProgram::encode_reference(std::span<const float> image_a) {
  check_image(image_a, "reference image");
  store_values(image_a, staging_in_->mapped(), element_);
  encode_->run();
  has_reference_ = true;
}

PoseVector SiameseProgram::estimate(std::span<const float> image_b) {
  if (!has_reference_) throw InputError("estimate() needs a reference: call encode_reference() first");
  check_image(image_b, "current image");
  store_values(image_b, staging_in_->mapped(), element_);
  estimate_->run();
  return read_output();
}

std::vector<float> SiameseProgram::encode_features(std::span<const float> image) {
  encode_reference(image);
  has_reference_ = false;  // the slot is the caller's now
  std::vector<std::byte> bytes(feature_bytes_);
  runtime::download(context_, runtime::BufferSlice::whole(*features_).sub(slot_of_a() * feature_bytes_, feature_bytes_),
                    std::span<std::byte>(bytes));
  std::vector<float> features(feature_count());
  load_values(bytes.data(), features, element_);
  return features;
}

PoseVector SiameseProgram::run_head(std::span<const float> features_a, std::span<const float> features_b) {
  if (features_a.size() != feature_count() || features_b.size() != feature_count())
    throw InputError("run_head() takes " + std::to_string(feature_count()) + " features per image");
  const runtime::BufferSlice all = runtime::BufferSlice::whole(*features_);
  // Per pair in an evaluation: fp32 features go up as they are, fp16 ones are rounded first.
  auto upload = [&](uint32_t slot, std::span<const float> features) {
    const runtime::BufferSlice destination = all.sub(slot * feature_bytes_, feature_bytes_);
    if (element_ == sizeof(float)) runtime::upload(context_, destination, features);
    else runtime::upload(context_, destination, std::span<const std::byte>(to_bytes(features, element_)));
  };
  upload(slot_of_a(), features_a);
  upload(1 - slot_of_a(), features_b);
  has_reference_ = false;
  head_only_->run();
  return read_output();
}

ProgramReport SiameseProgram::report() const {
  ProgramReport report;
  auto rows = [](const std::vector<std::unique_ptr<Layer>>& layers, const std::vector<Shape4>& shapes,
                 std::vector<ProgramReport::Row>& out) {
    for (size_t i = 0; i < layers.size(); ++i) {
      const auto* dense = dynamic_cast<const DenseLayer*>(layers[i].get());
      out.push_back({layers[i]->name(), layers[i]->kind(), layers[i]->variant(), shapes[i + 1],
                     layers[i]->weight_bytes(), dense ? dense->chunk_count() : 1});
    }
  };
  rows(arm_, arm_shapes_, report.arm);
  rows(head_, head_shapes_, report.head);
  report.precision = precision_;
  report.weight_bytes = weights_.allocated_bytes();
  report.activation_bytes = activation_bytes_;
  for (size_t i = 0; i < arm_.size(); ++i) report.unplanned_activation_bytes += arm_shapes_[i].bytes(element_);
  for (size_t j = 1; j < head_shapes_.size(); ++j) report.unplanned_activation_bytes += head_shapes_[j].bytes(element_);
  report.feature_bytes = 2 * feature_bytes_;
  report.staging_bytes = staging_bytes_;
  report.device_bytes = report.weight_bytes + report.activation_bytes + report.feature_bytes + report.staging_bytes;
  return report;
}

std::string ProgramReport::str() const {
  auto bytes = [](uint64_t b) {
    std::ostringstream s;
    s.precision(b < 1024 ? 0 : 2);
    if (b < 1024) s << b << " B";
    else if (b < 1048576) s << std::fixed << b / 1024.0 << " KiB";
    else s << std::fixed << b / 1048576.0 << " MiB";
    return s.str();
  };
  size_t width = 4;
  for (const auto* rows : {&arm, &head})
    for (const Row& r : *rows) width = std::max(width, r.name.size());
  std::ostringstream out;
  auto table = [&](const char* title, const std::vector<Row>& rows) {
    out << title << "\n";
    for (const Row& r : rows) {
      std::ostringstream line;
      line << "  " << std::left << std::setw(static_cast<int>(width) + 2) << r.name << std::setw(11) << r.kind
           << std::setw(10) << r.kernel << std::setw(16) << r.output.str();
      if (r.weight_bytes) line << "weights " << bytes(r.weight_bytes);
      if (r.weight_chunks > 1) line << " in " << r.weight_chunks << " bindings (the device's binding limit)";
      out << line.str() << "\n";
    }
  };
  table("arm (both images as one batch of 2, shared weights):", arm);
  table("head (on the two arms' features, concatenated in place):", head);
  out << "precision: " << name(precision) << " (weights " << (holds_fp16_weights(precision) ? "fp16" : "fp32")
      << ", activations " << (precision == Precision::fp16 ? "fp16" : "fp32") << "; biases and arithmetic fp32)\n";
  out << "device memory: weights " << bytes(weight_bytes) << ", activations " << bytes(activation_bytes)
      << " (planned from lifetimes; " << bytes(unplanned_activation_bytes) << " without), features "
      << bytes(feature_bytes) << ", staging " << bytes(staging_bytes) << "; total " << bytes(device_bytes) << "\n";
  return out.str();
}

}  // namespace vkservo::network
