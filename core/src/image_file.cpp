#include "vkservo/core/image_file.hpp"

#include "vkservo/core/error.hpp"
#include "vkservo/core/files.hpp"

namespace vkservo {
namespace {

uint32_t big_endian(std::string_view bytes, size_t at, int count) {
  uint32_t value = 0;
  for (int i = 0; i < count; ++i) value = value << 8 | static_cast<unsigned char>(bytes[at + i]);
  return value;
}

std::optional<ImageExtent> png_extent(std::string_view bytes) {
  // Signature, then the first chunk, IHDR: length, type, width, height (big-endian).
  constexpr std::string_view signature("\x89PNG\r\n\x1a\n", 8);
  if (bytes.size() < 24 || bytes.substr(0, 8) != signature || bytes.substr(12, 4) != "IHDR") return std::nullopt;
  return ImageExtent{big_endian(bytes, 16, 4), big_endian(bytes, 20, 4)};
}

std::optional<ImageExtent> jpeg_extent(std::string_view bytes) {
  if (bytes.size() < 4 || static_cast<unsigned char>(bytes[0]) != 0xFF || static_cast<unsigned char>(bytes[1]) != 0xD8)
    return std::nullopt;
  // Segments: FF, marker, 2-byte length (counting itself); the frame header (SOF0-15 but
  // DHT C4, JPG C8, DAC CC) holds precision, height, width.
  size_t at = 2;
  while (at + 4 <= bytes.size()) {
    if (static_cast<unsigned char>(bytes[at]) != 0xFF) return std::nullopt;
    const unsigned marker = static_cast<unsigned char>(bytes[at + 1]);
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
      at += 2;
      continue;
    }
    if (marker == 0xDA || marker == 0xD9) return std::nullopt;  // scan or end before any frame
    const uint32_t length = big_endian(bytes, at + 2, 2);
    const bool frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) {
      if (length < 7 || at + 9 > bytes.size()) return std::nullopt;
      return ImageExtent{big_endian(bytes, at + 7, 2), big_endian(bytes, at + 5, 2)};
    }
    if (length < 2) return std::nullopt;
    at += 2 + length;
  }
  return std::nullopt;
}

}  // namespace

std::optional<ImageExtent> image_extent_from_header(std::string_view bytes) {
  if (auto png = png_extent(bytes)) return png;
  return jpeg_extent(bytes);
}

void check_image_bytes(std::string_view bytes, std::string_view what) {
  if (bytes.size() > kMaxImageFileBytes)
    throw InputError(std::string(what) + ": " + std::to_string(bytes.size()) + " bytes, over the " +
                     std::to_string(kMaxImageFileBytes >> 20) + " MiB an image may have");
  if (const auto extent = image_extent_from_header(bytes);
      extent && (extent->width > kMaxImageSide || extent->height > kMaxImageSide))
    throw InputError(std::string(what) + ": its header claims " + std::to_string(extent->width) + "x" +
                     std::to_string(extent->height) + " pixels, over the " + std::to_string(kMaxImageSide) +
                     " per side vkservo decodes");
}

std::string read_image_file(const std::filesystem::path& path, std::string_view what) {
  std::string bytes = read_regular_file(path, kMaxImageFileBytes, what);
  check_image_bytes(bytes, std::string(what) + " " + path.string());
  return bytes;
}

}  // namespace vkservo
