#include "vkservo/network/layer.hpp"

#include "vkservo/core/error.hpp"
#include "vkservo/runtime/context.hpp"

namespace vkservo::network {

void Layer::fail(const std::string& what) const { throw InputError("layer " + name_ + " (" + kind() + "): " + what); }

std::pair<runtime::BufferSlice, runtime::BufferSlice> Layer::check_tensors(const TensorView& input,
                                                                           const TensorView& output) const {
  const Shape4 expected = output_shape(input.shape);
  if (!(output.shape == expected))
    fail("output is " + output.shape.str() + " but input " + input.shape.str() + " gives " + expected.str());
  auto check = [&](const TensorView& tensor, const char* role) {
    if (!tensor.slice.buffer) fail(std::string(role) + " has no buffer");
    if (tensor.element_bytes != activation_element_bytes(precision_))
      fail(std::string(role) + " holds " + std::to_string(tensor.element_bytes) + "-byte values; precision " +
           std::string(network::name(precision_)) + " takes " + std::to_string(activation_element_bytes(precision_)));
    if (tensor.slice.size < tensor.bytes())
      fail(std::string(role) + " buffer " + tensor.slice.describe() + " holds " + std::to_string(tensor.slice.size) +
           " bytes, " + tensor.shape.str() + " needs " + std::to_string(tensor.bytes()));
    if (tensor.slice.offset + tensor.slice.size > tensor.slice.buffer->size())
      fail(std::string(role) + " slice " + tensor.slice.describe() + " lies outside its buffer");
    return tensor.slice.sub(0, tensor.bytes());
  };
  return {check(input, "input"), check(output, "output")};
}

void Layer::check_activation_support() const {
  const std::string limit = activation_limit(precision_, context_.info());
  if (!limit.empty()) throw ShaderError("layer " + name_ + " (" + kind() + "): precision fp16 cannot run: " + limit);
}

runtime::BufferSlice Layer::check_workspace(const runtime::BufferSlice& workspace, const Shape4& input) const {
  const uint64_t bytes = workspace_bytes(input);
  if (!workspace.buffer || workspace.size < bytes)
    fail("the workspace " + (workspace.buffer ? workspace.describe() : std::string("(none)")) +
         " is shorter than the " + std::to_string(bytes) + " bytes input " + input.str() + " needs");
  return workspace.sub(0, bytes);
}

}  // namespace vkservo::network
