#include "vkservo/network/kernel_tuner.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "vkservo/core/error.hpp"
#include "vkservo/core/files.hpp"
#include "vkservo/network/conv2d_layer.hpp"
#include "vkservo/network/dense_layer.hpp"
#include "vkservo/network/kernel_variants.hpp"
#include "vkservo/network/layer_chain.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/shaders/shader_id.hpp"

namespace vkservo::network {
namespace {

constexpr uint64_t kMaxRecordBytes = uint64_t{16} << 20;  // thousands of lines; a record is ~100 lines

}  // namespace

std::vector<std::pair<std::string, KernelPolicy>> KernelTuner::variants(const OpCase& op,
                                                                        const runtime::DeviceInfo& device) {
  std::vector<std::pair<std::string, KernelPolicy>> out;
  // Every descriptor of the op (kernel_variants.cpp) that this device runs at this shape.
  for (const KernelVariant* v : variants_of(variant_op(op.params))) {
    KernelPolicy policy;
    policy.tuning = Tuning::off;
    bool runs = false;
    if (const auto* conv = std::get_if<Conv2dParams>(&op.params)) {
      policy.conv = static_cast<ConvKernel>(v->kernel);
      runs = Conv2dLayer::runs_on(policy.conv, device, *conv) &&
             Conv2dLayer::texel_limit(policy.conv, device, *conv, op.input.c / conv->groups, op.input).empty();
    } else if (std::holds_alternative<DenseParams>(op.params)) {
      policy.dense = static_cast<DenseKernel>(v->kernel);
      runs = DenseLayer::runs_on(policy.dense, device, op.input.features(), op.input.elements());
    } else {  // LRN, max pooling
      policy.window = static_cast<WindowKernel>(v->kernel);
      runs = device_has(*v, device) &&
             (policy.window != WindowKernel::texel || op.input.elements() <= device.max_texel_buffer_elements);
    }
    if (runs) out.emplace_back(v->name, policy);
  }
  return out;
}

namespace {

// Zero weights of the size the op takes: timing does not depend on the values.
LayerDesc timing_layer(const OpCase& op) {
  LayerDesc desc{op.name, op.params, {}, {}};
  if (const auto* conv = std::get_if<Conv2dParams>(&op.params)) {
    desc.weight.assign(
        size_t{conv->out_channels} * (op.input.c / std::max(conv->groups, 1u)) * conv->kernel_h * conv->kernel_w, 0.0f);
  } else if (const auto* dense = std::get_if<DenseParams>(&op.params)) {
    desc.weight.assign(size_t{dense->out_features} * op.input.features(), 0.0f);
  }
  return desc;
}

// One variant of one layer, made once and timed run by run (device time from timestamps,
// wall time where the device has none).
class VariantTimer {
 public:
  VariantTimer(runtime::Context& context, const OpCase& op, const KernelPolicy& policy)
      : chain_(context, op.input, /*timestamps=*/true, policy), input_(op.input.elements(), 0.5f) {
    chain_.add(timing_layer(op));
    chain_.build();
    chain_.run(input_);  // warm-up: first touch of memory, the driver's compile
  }
  double run() {
    const auto start = std::chrono::steady_clock::now();
    chain_.run(input_);
    const double wall = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const double device = chain_.sequence().total_milliseconds();
    const double ms = device > 0 ? device : wall;
    times_.insert(std::upper_bound(times_.begin(), times_.end(), ms), ms);  // kept sorted for the quantiles
    return ms;
  }
  size_t runs() const { return times_.size(); }
  // The q-quantile of the runs so far (nearest rank).
  double quantile(double q) const {
    return times_[std::min(times_.size() - 1, static_cast<size_t>(q * (times_.size() - 1) + 0.5))];
  }

 private:
  LayerChain chain_;
  std::vector<float> input_;
  std::vector<double> times_;  // ascending
};

// FNV-1a over every embedded shader: a build whose kernels changed measures afresh.
uint32_t kernels_hash() {
  uint32_t hash = 2166136261u;
  for (size_t i = 0; i < shaders::shader_count(); ++i)
    for (uint32_t word : shaders::spirv(static_cast<shaders::ShaderId>(i))) hash = (hash ^ word) * 16777619u;
  return hash;
}

std::string record_name(const runtime::DeviceInfo& device) {
  std::ostringstream name;
  name << "kernels-";
  for (uint8_t byte : device.pipeline_cache_uuid) name << std::hex << (byte >> 4) << (byte & 15);
  name << "-" << std::hex << device.driver_version << "-" << kernels_hash() << ".txt";
  return name.str();
}

}  // namespace

KernelTuner::KernelTuner(runtime::Context& context, std::filesystem::path directory) : context_(context) {
  if (directory.empty()) return;
  file_ = directory / record_name(context.info());
  std::string text;
  try {
    text = read_regular_file(file_, kMaxRecordBytes, "tuning record");
  } catch (const InputError& error) {
    // Missing is usual (nothing measured yet); anything else is said once, and measured anew.
    if (std::filesystem::exists(std::filesystem::symlink_status(file_)))
      std::cerr << "vkservo: " << error.what() << "; ignored\n";
  }
  std::istringstream in(text);
  std::string line;
  // key \t variant \t milliseconds; a line of anything else is dropped, and the record is
  // rewritten without it at the next save (a corrupt record is not kept).
  int dropped = 0;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string key, variant, ms;
    double milliseconds = -1;
    if (std::getline(fields, key, '\t') && std::getline(fields, variant, '\t') && std::getline(fields, ms)) {
      try {
        size_t used = 0;
        milliseconds = std::stod(ms, &used);
        if (used != ms.size()) milliseconds = -1;
      } catch (const std::exception&) {
      }
    }
    if (key.empty() || variant.empty() || !std::isfinite(milliseconds) || milliseconds < 0) {
      ++dropped;
      continue;
    }
    results_[key] = {variant, milliseconds, {}};
  }
  if (dropped > 0) {
    std::cerr << "vkservo: tuning record " << file_.string() << ": " << dropped
              << " damaged line(s) dropped; the record is rewritten without them\n";
    changed_ = true;
  }
}

bool KernelTuner::tunable(const OpCase& op, const runtime::DeviceInfo& device) {
  // The tuner's own bound per layer: timing every variant of a layer beyond these (a few
  // seconds of arithmetic a run on lavapipe, or more memory than a small device has) would
  // cost more than a good pick saves; such a layer keeps the automatic pick.
  if (op_flops(op) > kMaxTunedFlops || op_bytes(op) > kMaxTunedBytes) return false;
  return op.input.elements() > 0 && variants(op, device).size() > 1;
}

std::string KernelTuner::key(const OpCase& op) {
  std::ostringstream key;
  key << op_kind(op.params) << " " << op.input.str();
  if (const auto* c = std::get_if<Conv2dParams>(&op.params))
    key << " out " << c->out_channels << " k " << c->kernel_h << "x" << c->kernel_w << " s " << c->stride_h << "x"
        << c->stride_w << " p " << c->pad_top << "," << c->pad_left << "," << c->pad_bottom << "," << c->pad_right
        << " d " << c->dilation_h << "x" << c->dilation_w << " g " << c->groups << (c->relu ? " relu" : "");
  if (const auto* d = std::get_if<DenseParams>(&op.params))
    key << " out " << d->out_features << (d->relu ? " relu" : "");
  return key.str();
}

std::string KernelTuner::tile(const OpCase& op, const std::string& variant) {
  for (const KernelVariant* v : variants_of(variant_op(op.params)))
    if (v->name == variant) return tile_text(*v);
  return "-";  // a name this build does not know
}

const TuningResult* KernelTuner::recorded(const OpCase& op) const {
  const auto found = results_.find(key(op));
  return found == results_.end() ? nullptr : &found->second;
}

TuningResult KernelTuner::measure(const OpCase& op) {
  // Every variant three runs; a variant far behind the best so far (3x) stops there. Then
  // the two best run in turn, so both meet the same noise, until their interquartile ranges
  // part (the faster one's third quartile below the other's first) or a cap is reached: on a
  // shared machine three runs cannot outvote a 2x swing, and a record keeps the slower one.
  std::vector<std::pair<std::string, std::unique_ptr<VariantTimer>>> timers;
  double best = 0;
  for (const auto& [variant, policy] : variants(op, context_.info())) {
    std::unique_ptr<VariantTimer> timer;
    try {
      timer = std::make_unique<VariantTimer>(context_, op, policy);
    } catch (const InputError&) {
      continue;  // this shape is past a limit of the variant (a texel buffer's size, say): not a candidate
    }
    for (int run = 0; run < kFirstRuns; ++run)
      if (timer->run() > 3 * best && best > 0) break;  // far behind the best: no need for a median
    const double median = timer->quantile(0.5);
    if (best == 0 || median < best) best = median;
    timers.emplace_back(variant, std::move(timer));
  }
  TuningResult result;
  if (timers.empty()) return result;  // no variant ran: leave the layer's own pick
  const auto by_median = [](const auto& a, const auto& b) { return a.second->quantile(0.5) < b.second->quantile(0.5); };
  double spent = 0;
  for (int round = 0; timers.size() > 1 && round < kMoreRuns && spent < kMoreMilliseconds; ++round) {
    std::sort(timers.begin(), timers.end(), by_median);
    VariantTimer &first = *timers[0].second, &second = *timers[1].second;
    if (first.runs() >= 4 && second.runs() >= 4 && first.quantile(0.75) < second.quantile(0.25)) break;  // parted
    spent += first.run() + second.run();
  }
  std::sort(timers.begin(), timers.end(), by_median);
  for (const auto& [variant, timer] : timers) result.timings.emplace_back(variant, timer->quantile(0.5));
  result.variant = timers.front().first;
  result.milliseconds = timers.front().second->quantile(0.5);
  changed_ = true;
  return results_[key(op)] = result;
}

KernelPolicy KernelTuner::apply(const OpCase& op, KernelPolicy policy) const {
  const TuningResult* result = recorded(op);
  if (!result) return policy;
  // A record naming a variant this build does not know (or an old one) leaves the pick alone.
  try {
    if (std::holds_alternative<Conv2dParams>(op.params) && policy.conv == ConvKernel::automatic)
      policy.conv = parse_conv_kernel(result->variant, "tuning record");
    if (std::holds_alternative<DenseParams>(op.params) && policy.dense == DenseKernel::automatic)
      policy.dense = parse_dense_kernel(result->variant, "tuning record");
    if ((std::holds_alternative<LrnParams>(op.params) || std::holds_alternative<MaxPool2dParams>(op.params)) &&
        policy.window == WindowKernel::automatic)
      policy.window = parse_window_kernel(result->variant, "tuning record");
    policy.from_record = true;
  } catch (const std::exception&) {
  }
  return policy;
}

bool KernelTuner::save() const {
  if (!changed_ || file_.empty()) return true;
  std::error_code error;
  std::filesystem::create_directories(file_.parent_path(), error);
  std::ostringstream text;
  for (const auto& [key, result] : results_)
    text << key << "\t" << result.variant << "\t" << result.milliseconds << "\n";
  try {
    write_file_atomically(file_, text.str());  // readers see the old record or the new one
  } catch (const InputError& failure) {
    std::cerr << "vkservo: tuning record not saved (the next run measures again): " << failure.what() << "\n";
    return false;
  }
  return true;
}

}  // namespace vkservo::network
