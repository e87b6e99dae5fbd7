#include "vkservo/network/layer.hpp"

#include "vkservo/runtime/error.hpp"

namespace vkservo::network {

void Layer::fail(const std::string& what) const { throw InputError("layer " + name_ + " (" + kind() + "): " + what); }

void Layer::check_bound(const TensorView& tensor, const Shape4& expected, const char* role) const {
  if (!tensor.slice.buffer) fail(std::string(role) + " has no buffer");
  if (!(tensor.shape == expected))
    fail(std::string(role) + " is " + tensor.shape.str() + " but the layer was reshaped for " + expected.str());
  if (tensor.slice.size < expected.bytes())
    fail(std::string(role) + " buffer " + tensor.slice.describe() + " holds " + std::to_string(tensor.slice.size) +
         " bytes, " + expected.str() + " needs " + std::to_string(expected.bytes()));
  if (tensor.slice.offset + tensor.slice.size > tensor.slice.buffer->size())
    fail(std::string(role) + " slice " + tensor.slice.describe() + " lies outside its buffer");
}

}  // namespace vkservo::network
