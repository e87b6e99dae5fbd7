#pragma once
// Reads a Siamese pose network from an ONNX file exported from PyTorch.
//
// The model has two image inputs [1, 3, H, W]. From each input the importer follows the
// chain of nodes to the Concat that joins them, checks that both chains apply the same
// ops with the same attributes and the same initialisers (else names the first node
// where they differ), and maps them to layers:
//   arms: Conv, Relu (fused into the Conv before it), LRN — one ONNX LRN node, or the
//         ~30 nodes PyTorch 1.13 writes for nn.LocalResponseNorm (odd sizes) — MaxPool,
//         Flatten / Reshape to [N, -1] (views), Dropout and Identity (skipped);
//   head: Gemm, MatMul + Add, Relu (fused), Dropout, Identity, Flatten;
//   after the last dense layer: the quaternion normalisation F.normalize writes
//         (Slice, ReduceL2, Clip, Expand, Div, Concat ...), done on the host instead.
// Everything else is a ModelError naming the file, the node, its op and what is
// supported. Metadata keys written by tools/export_onnx.py (vkservo.preprocess,
// vkservo.channel_order, vkservo.label_convention) set preprocessing and convention.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "vkservo/network/network_desc.hpp"

namespace vkservo::network {

// Protobuf parses messages of up to 2 GiB; a model file past that (or not a regular
// file: a device, a FIFO) is refused before it is read.
inline constexpr uintmax_t kMaxModelBytes = uintmax_t{2} << 30;

NetworkDesc import_onnx(const std::filesystem::path& file);
// The same from bytes in memory; `source` names them in error messages.
NetworkDesc import_onnx_bytes(std::string_view bytes, const std::string& source);

}  // namespace vkservo::network
