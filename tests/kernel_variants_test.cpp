// The kernel variants as data (network/kernel_variants.hpp): every descriptor has its
// shader at every precision, is offered to the tuner on some layer, names round-trip, and
// docs/reference.md's table is the one the descriptors print. (The op tests take their
// variant lists from the descriptors, so none is left untested.)
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "vkservo/core/error.hpp"
#include "vkservo/network/kernel_tuner.hpp"
#include "vkservo/network/kernel_variants.hpp"
#include "vkservo/network/op_params.hpp"
#include "vulkan_fixture.hpp"

namespace vkservo::testing {
namespace {

using network::KernelVariant;
using network::OpCase;
using network::Precision;
using network::VariantOp;

TEST(KernelVariants, EveryDescriptorHasItsShaderAtEveryPrecision) {
  for (const KernelVariant& v : network::kernel_variants())
    for (Precision precision : {Precision::fp32, Precision::fp16_weights, Precision::fp16}) {
      // LRN and pooling hold no weights, so fp16-weights runs their fp32 build.
      const shaders::ShaderId id = network::shader_at(v, precision);
      const std::string_view built = shaders::name(id);
      EXPECT_EQ(built.substr(0, v.shader.size()), v.shader) << v.name;
      EXPECT_EQ(built.ends_with("_h16"), precision == Precision::fp16) << built;
      EXPECT_FALSE(shaders::spirv(id).empty()) << built;
    }
  for (const KernelVariant& v : network::kernel_variants()) {
    std::istringstream passes{std::string(v.passes_before)};
    for (std::string pass; passes >> pass;) EXPECT_TRUE(shaders::find(pass)) << v.name << ": " << pass;
  }
  EXPECT_FALSE(shaders::find("conv2d_texel_w16")) << "texel weights are an RGBA16F view of the fp32 build";
}

TEST(KernelVariants, NamesRoundTripAndAutomaticIsNoVariant) {
  for (const KernelVariant* v : network::variants_of(VariantOp::conv2d))
    EXPECT_EQ(network::name(network::parse_conv_kernel(v->name, "test")), v->name);
  for (const KernelVariant* v : network::variants_of(VariantOp::dense))
    EXPECT_EQ(network::name(network::parse_dense_kernel(v->name, "test")), v->name);
  // One WindowKernel names LRN's and pooling's variants: they must match, name for name.
  const auto lrn = network::variants_of(VariantOp::lrn), pool = network::variants_of(VariantOp::maxpool2d);
  ASSERT_EQ(lrn.size(), pool.size());
  for (size_t i = 0; i < lrn.size(); ++i) {
    EXPECT_EQ(lrn[i]->name, pool[i]->name);
    EXPECT_EQ(lrn[i]->kernel, pool[i]->kernel);
  }
  EXPECT_THROW(network::variant_of(network::ConvKernel::automatic), InputError);
  EXPECT_THROW(network::parse_conv_kernel("texel64", "test"), InputError);
}

// A descriptor the tuner never offers would never be picked by measurement.
class KernelVariantsOnDevice : public VulkanTest {};
TEST_F(KernelVariantsOnDevice, EveryDescriptorTheDeviceRunsIsOfferedToTheTuner) {
  std::vector<OpCase> ops = network::paper_op_cases(1, 1);
  // And small ones, within the texel limits of a small device (VKSERVO_LIMITS).
  ops.push_back({"conv3x3", {1, 16, 13, 13}, network::square_conv(24, 3, 1, 1, 1, true)});
  ops.push_back({"lrn", {1, 16, 7, 9}, network::LrnParams{5, 1e-4f, 0.75f, 1.0f}});
  ops.push_back({"pool", {1, 16, 7, 9}, network::square_pool(3, 2, true)});
  ops.push_back({"dense", {1, 128, 1, 1}, network::DenseParams{8, false}});
  for (const KernelVariant& v : network::kernel_variants()) {
    if (!network::device_has(v, context().info())) {
      std::cout << context().info().name << " lacks what " << name(v.op) << " " << v.name << " needs\n";
      continue;
    }
    bool offered = false;
    for (const OpCase& op : ops)
      if (network::variant_op(op.params) == v.op)
        for (const auto& [variant, policy] : network::KernelTuner::variants(op, context().info()))
          offered = offered || variant == v.name;
    EXPECT_TRUE(offered) << name(v.op) << " " << v.name << " is never offered to the tuner";
  }
}

TEST(KernelVariants, TheReferenceTableIsTheDescriptors) {
  std::ifstream in(std::string(VKSERVO_SOURCE_DIR) + "/docs/reference.md");
  ASSERT_TRUE(in) << "docs/reference.md";
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str(), begin = "<!-- kernels: vkservo kernels --markdown -->\n",
                    end = "<!-- /kernels -->";
  const size_t from = doc.find(begin), to = doc.find(end);
  ASSERT_NE(from, std::string::npos) << "docs/reference.md has no '" << begin << "'";
  ASSERT_NE(to, std::string::npos);
  EXPECT_EQ(doc.substr(from + begin.size(), to - from - begin.size()), network::variant_table_markdown())
      << "regenerate the table with: build/apps/vkservo kernels --markdown";
}

}  // namespace
}  // namespace vkservo::testing
