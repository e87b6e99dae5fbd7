// The runtime's reading of each embedded shader's SPIR-V (runtime/shader_interface.hpp)
// against an independent one: glslang's own reflection (-q) of the same source and
// defines, and the constant_id declarations of its preprocessed GLSL (-E). Then the
// pipeline and push-constant checks built on it, each given a deliberate mismatch.
#include <gtest/gtest.h>

#include <bit>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>

#include "vkservo/core/error.hpp"
#include "vkservo/network/kernel_shader.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/runtime/pipeline.hpp"
#include "vkservo/runtime/push_constants.hpp"
#include "vkservo/runtime/shader_interface.hpp"
#include "vulkan_fixture.hpp"

namespace vkservo::testing {
namespace {

using runtime::PipelineDesc;
using runtime::ShaderInterface;
using shaders::ShaderId;

std::string run_command(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return {};
  std::string text;
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) text.append(buffer, n);
  ::pclose(pipe);
  return text;
}

struct ShaderBuild {
  std::string name, source, defines;
};

std::vector<ShaderBuild> manifest() {
  std::ifstream in(VKSERVO_SHADER_MANIFEST);
  std::vector<ShaderBuild> builds;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    ShaderBuild build;
    fields >> build.name >> build.source;
    for (std::string define; fields >> define;) build.defines += " " + define;
    builds.push_back(build);
  }
  return builds;
}

// glslang's view: bindings by name (binding number, texel buffer or not), the push
// block's size and its members' offsets, the specialisation constants by id.
struct GlslangView {
  std::map<std::string, std::pair<int, bool>> bindings;
  int push_bytes = 0;
  std::map<std::string, int> push_offsets;
  std::map<uint32_t, std::string> constants;
};

GlslangView glslang_view(const ShaderBuild& build) {
  const std::string include = build.source.substr(0, build.source.rfind('/'));
  const std::string flags = " -I" + include + build.defines + " " + build.source;
  const std::string reflection =
      run_command(std::string(VKSERVO_GLSLANG) + " -V --target-env vulkan1.1 -q -o /dev/null" + flags);
  GlslangView view;
  const std::regex entry(R"(^(\w+)(\.(\w+))?: offset (-?\d+), type (\w+), size (\d+), index -?\d+, binding (-?\d+))");
  std::map<std::string, int> member_offsets;  // "Block.member"
  std::string push_block;
  std::string section;
  std::istringstream lines(reflection);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line.back() == ':') section = line;
    std::smatch m;
    if (!std::regex_search(line, m, entry)) continue;
    const int binding = std::stoi(m[7]);
    if (m[2].matched) {
      member_offsets[m[1].str() + "." + m[3].str()] = std::stoi(m[4]);
    } else if (section == "Uniform reflection:" && binding >= 0) {
      view.bindings[m[1]] = {binding, true};  // a textureBuffer
    } else if (section.find("block reflection") != std::string::npos) {
      if (binding >= 0) view.bindings[m[1]] = {binding, false};
      else push_block = m[1], view.push_bytes = std::stoi(m[6]);
    }
  }
  for (const auto& [name, offset] : member_offsets)
    if (name.starts_with(push_block + ".")) view.push_offsets[name.substr(push_block.size() + 1)] = offset;
  const std::string preprocessed = run_command(std::string(VKSERVO_GLSLANG) + " -E" + flags);
  const std::regex constant(R"(constant_id\s*=\s*(\d+)\s*\)\s*const\s+\w+\s+(\w+))");
  for (std::sregex_iterator it(preprocessed.begin(), preprocessed.end(), constant), end; it != end; ++it)
    view.constants[static_cast<uint32_t>(std::stoul((*it)[1]))] = (*it)[2];
  if (preprocessed.find("local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2") != std::string::npos)
    for (uint32_t id = 0; id < 3; ++id) view.constants[id] = std::string("local_size_") + "xyz"[id];
  return view;
}

ShaderId shader_named(const std::string& name) {
  for (size_t i = 0; i < shaders::shader_count(); ++i)
    if (shaders::name(static_cast<ShaderId>(i)) == name) return static_cast<ShaderId>(i);
  ADD_FAILURE() << "no embedded shader " << name;
  return ShaderId{};
}

TEST(ShaderInterface, EveryEmbeddedShaderReadsAsGlslangReflectsIt) {
  const std::vector<ShaderBuild> builds = manifest();
  ASSERT_EQ(builds.size(), shaders::shader_count()) << VKSERVO_SHADER_MANIFEST;
  for (const ShaderBuild& build : builds) {
    SCOPED_TRACE(build.name + " (" + build.source + build.defines + ")");
    const ShaderInterface ours = runtime::reflect_shader(shaders::spirv(shader_named(build.name)), build.name);
    const GlslangView theirs = glslang_view(build);
    ASSERT_FALSE(theirs.constants.empty()) << "glslang gave nothing: is " << VKSERVO_GLSLANG << " there?";

    std::map<std::string, std::pair<int, bool>> our_bindings;
    for (const auto& b : ours.bindings)
      our_bindings[b.name] = {static_cast<int>(b.binding), b.type == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER};
    EXPECT_EQ(our_bindings, theirs.bindings);

    EXPECT_EQ(static_cast<int>(ours.push_constant_bytes), theirs.push_bytes);
    // glslang lists the members the shader reads; the block holds them all.
    for (const auto& [name, offset] : theirs.push_offsets) {
      const runtime::PushMember* member = ours.push_member(name);
      ASSERT_NE(member, nullptr) << name;
      EXPECT_EQ(static_cast<int>(member->offset), offset) << name;
    }
    std::map<uint32_t, std::string> our_constants;
    for (const auto& c : ours.constants) our_constants[c.id] = c.name;
    EXPECT_EQ(our_constants, theirs.constants);
  }
}

TEST(ShaderInterface, DamagedSpirvIsAShaderErrorNotACrash) {
  const auto words = shaders::spirv(ShaderId::conv2d_texel);
  EXPECT_THROW(runtime::reflect_shader(words.first(3), "cut"), ShaderError);
  std::vector<uint32_t> copy(words.begin(), words.end());
  copy[0] = 0xDEADBEEF;
  EXPECT_THROW(runtime::reflect_shader(copy, "magic"), ShaderError);
  // Fresh random cuts (past the 5-word header) and word changes: an interface or a
  // ShaderError, never anything else.
  std::mt19937 rng(std::random_device{}());
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint32_t> damaged(words.begin(),
                                  words.begin() + std::uniform_int_distribution<size_t>(6, words.size())(rng));
    for (int k = 0; k < 3; ++k)
      damaged[std::uniform_int_distribution<size_t>(5, damaged.size() - 1)(rng)] = static_cast<uint32_t>(rng());
    try {
      runtime::reflect_shader(damaged, "damaged");
    } catch (const ShaderError&) {
    }
  }
}

class ShaderInterfaceMismatch : public VulkanTest {
 protected:
  // A description's error, or "" when it was accepted.
  std::string refusal(const PipelineDesc& desc) {
    try {
      context().pipeline(desc);
      return "";
    } catch (const ShaderError& error) {
      return error.what();
    }
  }
};

// conv2d_texel.comp reads x (binding 0, R32F) and w (binding 1, RGBA32F) as texel buffers,
// writes storage buffers, and declares 8 constants after the local size.
PipelineDesc texel_conv() {
  return {network::kernel_shader(ShaderId::conv2d_texel),
          {64, 1, 1},
          {{"RELU", 0},
           {"PIXELS", 8},
           {"CHANNEL_VECS", 2},
           {"KERNEL_H", 3},
           {"KERNEL_W", 3},
           {"STRIDE_W", 1},
           {"DILATION_W", 1},
           {"IN_PER_GROUP", 4}},
          {VK_FORMAT_R32_SFLOAT, VK_FORMAT_R32G32B32A32_SFLOAT}};
}

TEST_F(ShaderInterfaceMismatch, EachDeliberateMismatchIsNamed) {
  EXPECT_EQ(refusal(texel_conv()), "");

  PipelineDesc storage_for_texel = texel_conv();
  storage_for_texel.texel_formats = {};
  EXPECT_NE(refusal(storage_for_texel)
                .find("shader conv2d_texel: binding 0 (x) is a uniform texel buffer in the shader, "
                      "a storage buffer in the pipeline description"),
            std::string::npos)
      << refusal(storage_for_texel);

  PipelineDesc texel_for_storage = texel_conv();
  texel_for_storage.texel_formats.push_back(VK_FORMAT_R32_SFLOAT);  // binding 2, Bias
  EXPECT_NE(refusal(texel_for_storage).find("binding 2 (Bias) is a storage buffer in the shader"), std::string::npos)
      << refusal(texel_for_storage);

  PipelineDesc one_constant_short = texel_conv();
  one_constant_short.constants.pop_back();
  EXPECT_NE(refusal(one_constant_short)
                .find("shader conv2d_texel: specialisation constant IN_PER_GROUP (constant_id "
                      "10) is not given"),
            std::string::npos)
      << refusal(one_constant_short);
  PipelineDesc misspelt = texel_conv();
  misspelt.constants[1].name = "PIXEL";
  EXPECT_NE(refusal(misspelt).find("specialisation constant PIXELS (constant_id 4) is not given"), std::string::npos)
      << refusal(misspelt);
  misspelt.constants.push_back({"PIXELS", 8});
  EXPECT_NE(refusal(misspelt).find("shader conv2d_texel declares no specialisation constant PIXEL (it declares: RELU, "
                                   "PIXELS, CHANNEL_VECS"),
            std::string::npos)
      << refusal(misspelt);

  PipelineDesc five_formats = texel_conv();
  five_formats.texel_formats.resize(5, VK_FORMAT_UNDEFINED);
  EXPECT_NE(refusal(five_formats).find("5 texel formats for its 4 bindings"), std::string::npos)
      << refusal(five_formats);
}

TEST_F(ShaderInterfaceMismatch, PushConstantsAreSetByNameTypeAndRange) {
  const runtime::ComputePipeline& lrn = context().pipeline(
      {network::kernel_shader(ShaderId::lrn), {64, 1, 1}, {{"SIZE", 5}, {"RUN", 4}, {"BETA_THREE_QUARTERS", 1}}});
  runtime::PushConstants push(lrn);
  push.set("invocations", 10).set("channels", 3u).set("plane", uint64_t{49});
  push.set("alpha_over_size", 1e-4f).set("beta", 0.75f);
  try {
    (void)push.bytes();
    ADD_FAILURE() << "bytes() with bias unset";
  } catch (const ShaderError& error) {
    EXPECT_NE(std::string(error.what()).find("shader lrn: push constant bias was not set"), std::string::npos)
        << error.what();
  }
  push.set("bias", 2.0f);
  const auto bytes = push.bytes();
  ASSERT_EQ(bytes.size(), lrn.interface().push_constant_bytes);
  // Each value at the offset the shader reads it from.
  const auto at = [&](const char* name) {
    uint32_t bits = 0;
    std::memcpy(&bits, bytes.data() + lrn.interface().push_member(name)->offset, 4);
    return bits;
  };
  EXPECT_EQ(at("plane"), 49u);
  EXPECT_EQ(std::bit_cast<float>(at("bias")), 2.0f);

  const auto message = [&](auto&& set) -> std::string {
    try {
      set();
      return "";
    } catch (const ShaderError& error) {
      return error.what();
    }
  };
  EXPECT_NE(message([&] { push.set("stride", 1); }).find("shader lrn: its push constants have no member stride"),
            std::string::npos);
  EXPECT_NE(message([&] { push.set("beta", 1); }).find("push constant beta is a float, given an integer"),
            std::string::npos);
  EXPECT_NE(message([&] { push.set("channels", 1.5f); }).find("push constant channels is an integer, given a float"),
            std::string::npos);
  EXPECT_NE(message([&] { push.set("channels", -1); }).find("push constant channels = -1 is outside uint32"),
            std::string::npos);
  EXPECT_NE(message([&] { push.set("plane", uint64_t{1} << 32); }).find("= 4294967296 is outside uint32"),
            std::string::npos);
}

}  // namespace
}  // namespace vkservo::testing
