#pragma once
// --model and the overrides of its metadata, as the model commands take them.
#include <CLI/CLI.hpp>
#include <string>
#include <utility>

#include "kernel_options.hpp"
#include "model_check.hpp"
#include "vkservo/network/onnx_import.hpp"

namespace vkservo::apps {

struct ModelOptions {
  std::string model;
  std::string scale, channel_order, convention;  // overrides of the model's metadata
  std::optional<network::Precision> precision;

  void add_to(CLI::App* command) {
    command
        ->add_option("--model", model, "ONNX model exported by tools/export_onnx.py (or any two-input Siamese export)")
        ->required()
        ->transform(model_file());
    command
        ->add_option("--preprocess", scale,
                     "caffe_mean (0-255 minus the ImageNet mean) or unit (0-1); default: the model's metadata")
        ->check(CLI::IsMember({"caffe_mean", "unit"}));
    command->add_option("--channel-order", channel_order, "rgb or bgr; default: the model's metadata")
        ->check(CLI::IsMember({"rgb", "bgr"}));
    command->add_option("--convention", convention, "label convention: paper (T_A x T_B^-1) or code (T_B^-1 x T_A)")
        ->check(CLI::IsMember({"paper", "code"}));
    add_precision_option(command, precision);
  }

  network::NetworkDesc load() const {
    network::NetworkDesc desc = network::import_onnx(model);
    const auto crop = desc.preprocess.crop;  // the model's window stays whatever the scale
    if (scale == "caffe_mean") desc.preprocess = network::PreprocessSpec::caffe_mean_bgr();
    if (scale == "unit") desc.preprocess = network::PreprocessSpec::unit_scale(desc.preprocess.rgb);
    desc.preprocess.crop = crop;
    if (!channel_order.empty()) desc.preprocess = desc.preprocess.with_channel_order(channel_order == "rgb");
    if (!convention.empty()) desc.convention = convention == "code" ? LabelConvention::code : LabelConvention::paper;
    return desc;
  }
};

}  // namespace vkservo::apps
