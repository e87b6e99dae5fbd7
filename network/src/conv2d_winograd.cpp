#include "conv2d_winograd.hpp"

#include <algorithm>
#include <array>

#include "vkservo/network/kernel_shader.hpp"
#include "vkservo/network/kernel_variants.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/runtime/descriptor_arena.hpp"
#include "vkservo/runtime/pipeline.hpp"
#include "vkservo/runtime/sequence.hpp"

namespace vkservo::network::winograd {
namespace {

constexpr uint32_t kPositions = 16;   // the 4x4 transformed tile
constexpr uint32_t kChannelVecs = 2;  // output channels / 4 per product invocation
constexpr uint32_t kBlockChannels = 4 * kChannelVecs;
constexpr uint32_t kMaxTilesPerInvocation = 8;
constexpr uint32_t kWorkgroup = 64;
constexpr uint64_t kTexelBytes = 16;  // RGBA32F

// What the three passes need to know of one input shape.
struct Geometry {
  uint32_t tiles_y, tiles_x, tiles;   // 2x2 output tiles, every image of the batch
  uint32_t quads;                     // input channels of a group / 4, rounded up
  uint32_t blocks_per_group, blocks;  // output channel blocks
  uint64_t transformed_bytes, product_offset, product_bytes;
};

Geometry geometry(runtime::Context& context, const Conv2dParams& p, uint32_t in_per_group, const Shape4& input,
                  const Shape4& output) {
  Geometry g{};
  g.tiles_y = runtime::ceil_div(output.h, 2);
  g.tiles_x = runtime::ceil_div(output.w, 2);
  g.tiles = input.n * g.tiles_y * g.tiles_x;
  g.quads = runtime::ceil_div(in_per_group, 4);
  g.blocks_per_group = runtime::ceil_div(p.out_channels / p.groups, kBlockChannels);
  g.blocks = p.groups * g.blocks_per_group;
  g.transformed_bytes = uint64_t{kPositions} * p.groups * g.quads * g.tiles * kTexelBytes;
  const runtime::DeviceInfo& device = context.info();
  const uint64_t alignment = std::max<uint64_t>(
      {kTexelBytes, device.min_storage_buffer_offset_alignment, device.min_texel_buffer_offset_alignment});
  g.product_offset = (g.transformed_bytes + alignment - 1) / alignment * alignment;
  g.product_bytes = uint64_t{kPositions} * g.tiles * g.blocks * kChannelVecs * kTexelBytes;
  return g;
}

}  // namespace

std::vector<float> transform_weights(const std::vector<float>& weight, const Conv2dParams& p, uint32_t in_per_group) {
  // G = [1 0 0; 1/2 1/2 1/2; 1/2 -1/2 1/2; 0 0 1]
  constexpr float G[4][3] = {{1, 0, 0}, {0.5f, 0.5f, 0.5f}, {0.5f, -0.5f, 0.5f}, {0, 0, 1}};
  const uint32_t out_per_group = p.out_channels / p.groups;
  const uint32_t blocks_per_group = runtime::ceil_div(out_per_group, kBlockChannels);
  const uint32_t blocks = p.groups * blocks_per_group;
  const size_t channels = size_t{runtime::ceil_div(in_per_group, 4)} * 4;
  std::vector<float> packed(size_t{kPositions} * blocks * channels * kBlockChannels, 0.0f);
  for (uint32_t oc = 0; oc < p.out_channels; ++oc) {
    const uint32_t in_group = oc % out_per_group;
    const size_t block = size_t{oc / out_per_group} * blocks_per_group + in_group / kBlockChannels;
    const uint32_t lane = in_group % kBlockChannels;  // channel vector x 4 + component
    for (uint32_t ic = 0; ic < in_per_group; ++ic) {
      const float* g = &weight[(size_t{oc} * in_per_group + ic) * 9];
      float gg[4][3];  // G g
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 3; ++j) gg[i][j] = G[i][0] * g[0 * 3 + j] + G[i][1] * g[1 * 3 + j] + G[i][2] * g[2 * 3 + j];
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          const float u = gg[i][0] * G[j][0] + gg[i][1] * G[j][1] + gg[i][2] * G[j][2];  // (G g) G^T
          const size_t xi = size_t(i) * 4 + j;
          packed[((xi * blocks + block) * channels + ic) * kBlockChannels + lane] = u;
        }
    }
  }
  return packed;
}

uint64_t weight_texels(const Conv2dParams& p, uint32_t in_per_group) {
  const uint64_t blocks = uint64_t{p.groups} * runtime::ceil_div(p.out_channels / p.groups, kBlockChannels);
  return uint64_t{kPositions} * blocks * runtime::ceil_div(in_per_group, 4) * 4 * kBlockChannels / 4;
}

uint64_t transformed_texels(const Conv2dParams& p, uint32_t in_per_group, const Shape4& input, const Shape4& output) {
  const uint64_t tiles = uint64_t{input.n} * runtime::ceil_div(output.h, 2) * runtime::ceil_div(output.w, 2);
  return uint64_t{kPositions} * p.groups * runtime::ceil_div(in_per_group, 4) * tiles;
}

uint64_t workspace_bytes(runtime::Context& context, const Conv2dParams& params, uint32_t in_per_group,
                         const Shape4& input, const Shape4& output) {
  const Geometry g = geometry(context, params, in_per_group, input, output);
  return g.product_offset + g.product_bytes;
}

void record(runtime::Context& context, runtime::Sequence& sequence, runtime::DescriptorArena& arena,
            const Conv2dParams& p, uint32_t in_per_group, const Shape4& i, const Shape4& o, const Bindings& b,
            const std::string& layer, Precision precision) {
  const bool fp16_weights = holds_fp16_weights(precision), half = precision == Precision::fp16;
  const Geometry g = geometry(context, p, in_per_group, i, o);
  const runtime::BufferSlice transformed = b.workspace.sub(0, g.transformed_bytes);
  const runtime::BufferSlice product = b.workspace.sub(g.product_offset, g.product_bytes);
  constexpr VkFormat r32 = VK_FORMAT_R32_SFLOAT, rgba32 = VK_FORMAT_R32G32B32A32_SFLOAT, storage = VK_FORMAT_UNDEFINED;
  {
    const runtime::ComputePipeline& pipeline = context.pipeline({kernel_shader(shaders::ShaderId::winograd_input),
                                                                 {kWorkgroup, 1, 1},
                                                                 {{"IN_PER_GROUP", in_per_group}},
                                                                 {half ? VK_FORMAT_R16_SFLOAT : r32, storage}});
    const runtime::BufferSlice bindings[] = {b.input, transformed};
    runtime::PushConstants push(pipeline);
    push.set("in_channels", i.c).set("in_height", i.h).set("in_width", i.w);
    push.set("tiles_y", g.tiles_y).set("tiles_x", g.tiles_x).set("tiles", g.tiles);
    push.set("pad_top", p.pad_top).set("pad_left", p.pad_left).set("groups", p.groups);
    sequence.dispatch(pipeline, arena.allocate(pipeline, bindings), push,
                      {runtime::ceil_div(g.tiles, kWorkgroup), p.groups * g.quads, 1}, {b.input}, {transformed},
                      layer + " input transform");
  }
  {
    // As few tiles per invocation as keep the blocks at ceil(tiles / 8): 49 tiles take 7 of 7.
    const uint32_t per_invocation = runtime::ceil_div(g.tiles, runtime::ceil_div(g.tiles, kMaxTilesPerInvocation));
    const uint32_t tile_blocks = runtime::ceil_div(g.tiles, per_invocation);
    const runtime::ComputePipeline& pipeline =
        context.pipeline({kernel_shader(shaders::ShaderId::winograd_gemm),
                          {kWorkgroup, 1, 1},
                          {{"PIXELS", per_invocation}, {"CHANNEL_VECS", kChannelVecs}, {"QUADS", g.quads}},
                          {rgba32, fp16_weights ? VK_FORMAT_R16G16B16A16_SFLOAT : rgba32, storage}});
    const runtime::BufferSlice bindings[] = {transformed, b.weight, product};
    runtime::PushConstants push(pipeline);
    push.set("tiles", g.tiles).set("tile_blocks", tile_blocks).set("blocks", g.blocks);
    push.set("blocks_per_group", g.blocks_per_group);
    sequence.dispatch(pipeline, arena.allocate(pipeline, bindings), push,
                      {runtime::ceil_div(uint64_t{kPositions} * tile_blocks, kWorkgroup), g.blocks, 1},
                      {transformed, b.weight}, {product}, layer + " product");
  }
  {
    const runtime::ComputePipeline& pipeline =
        context.pipeline({kernel_shader(shader_at(variant_of(ConvKernel::winograd), precision)),
                          {kWorkgroup, 1, 1},
                          {{"RELU", p.relu}, {"CHANNEL_VECS", kChannelVecs}},
                          {rgba32, storage, storage}});
    const runtime::BufferSlice bindings[] = {product, b.bias, b.output};
    runtime::PushConstants push(pipeline);
    push.set("out_channels", o.c).set("out_height", o.h).set("out_width", o.w);
    push.set("tiles_y", g.tiles_y).set("tiles_x", g.tiles_x).set("tiles", g.tiles);
    push.set("blocks", g.blocks).set("blocks_per_group", g.blocks_per_group).set("groups", p.groups);
    sequence.dispatch(pipeline, arena.allocate(pipeline, bindings), push,
                      {runtime::ceil_div(g.tiles, kWorkgroup), g.blocks * kChannelVecs, 1}, {product, b.bias},
                      {b.output}, layer + " output transform");
  }
}

}  // namespace vkservo::network::winograd
