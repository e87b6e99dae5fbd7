// Winograd F(2x2, 3x3) for 3x3, stride-1, undilated convolutions (Lavin and Gray, 2016):
// each 2x2 output tile is A^T [(G g G^T) . (B^T d B)] A over a 4x4 input patch d, 16
// multiplies per input/output channel pair where the direct form needs 36. Three passes:
//   winograd_input.comp   d -> V = B^T d B            V: RGBA32F [16][groups][quads][tiles]
//   winograd_gemm.comp    M[xi] = V[xi] x U[xi]       M: RGBA32F [16][tiles][out_quads]
//   winograd_output.comp  y = A^T M A + bias (ReLU)   y: NCHW
// U = G g G^T is computed once on the host (network/src/conv2d_winograd.cpp):
//   RGBA32F [16][blocks][quads * 4][CHANNEL_VECS], a block being CHANNEL_VECS x 4
//   consecutive output channels of one group, zero past the group's channels.
// `tiles` counts the tiles of every image of the batch (n, tile_y, tile_x); a quad is 4
// consecutive input channels of a group, zero past the group's channels.
const uint WINOGRAD_POSITIONS = 16;  // xi: the 4x4 transformed tile
