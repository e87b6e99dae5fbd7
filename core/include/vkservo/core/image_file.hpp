#pragma once
// Image files checked before a decoder sees them: a decoder given a header that claims
// 2^31 pixels allocates first and fails later (OpenCV throws past 2^30 pixels, and
// allocates gigabytes below that).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace vkservo {

// Larger than any camera's frame and than any model's input (16384 per side, too).
constexpr uint64_t kMaxImageSide = 16384;
constexpr uint64_t kMaxImageFileBytes = uint64_t{256} << 20;

struct ImageExtent {
  uint64_t width = 0, height = 0;
};

// The image formats vkservo decodes, each by a widely used decoder (libpng,
// libjpeg-turbo, OpenCV's own BMP and PNM readers, libtiff, libwebp).
enum class ImageFormat { png, jpeg, bmp, pnm, tiff, webp };
inline constexpr std::string_view kImageFormatsTaken = "PNG, JPEG, BMP, PNM (PBM/PGM/PPM), TIFF or WebP";

// The format whose signature starts `bytes`; nullopt for any other.
std::optional<ImageFormat> image_format_from_signature(std::string_view bytes);

// The size an image's header claims; nullopt for another format or a header that does
// not say (the decoder then judges it).
std::optional<ImageExtent> image_extent_from_header(std::string_view bytes);

// Refuses (InputError naming `what`) bytes that are empty, over kMaxImageFileBytes, of
// a format other than ImageFormat's or whose header claims more than kMaxImageSide
// pixels a side.
void check_image_bytes(std::string_view bytes, std::string_view what);

// A file's bytes, ready for cv::imdecode: a regular file of at most kMaxImageFileBytes
// whose header claims at most kMaxImageSide pixels per side. InputError otherwise,
// naming `what` ("image", "texture") and the path.
std::string read_image_file(const std::filesystem::path& path, std::string_view what = "image");

}  // namespace vkservo
