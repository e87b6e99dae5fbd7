#include "vkservo/core/image_file.hpp"

#include <algorithm>
#include <cctype>

#include "vkservo/core/error.hpp"
#include "vkservo/core/files.hpp"

namespace vkservo {
namespace {

uint32_t big_endian(std::string_view bytes, size_t at, int count) {
  uint32_t value = 0;
  for (int i = 0; i < count; ++i) value = value << 8 | static_cast<unsigned char>(bytes[at + i]);
  return value;
}

uint32_t little_endian(std::string_view bytes, size_t at, int count) {
  uint32_t value = 0;
  for (int i = count - 1; i >= 0; --i) value = value << 8 | static_cast<unsigned char>(bytes[at + i]);
  return value;
}

bool starts_with(std::string_view bytes, std::string_view prefix) { return bytes.substr(0, prefix.size()) == prefix; }

std::optional<ImageExtent> png_extent(std::string_view bytes) {
  // Signature, then the first chunk, IHDR: length, type, width, height (big-endian).
  constexpr std::string_view signature("\x89PNG\r\n\x1a\n", 8);
  if (bytes.size() < 24 || bytes.substr(0, 8) != signature || bytes.substr(12, 4) != "IHDR") return std::nullopt;
  return ImageExtent{big_endian(bytes, 16, 4), big_endian(bytes, 20, 4)};
}

std::optional<ImageExtent> jpeg_extent(std::string_view bytes) {
  if (bytes.size() < 4 || !starts_with(bytes, "\xFF\xD8\xFF")) return std::nullopt;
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

std::optional<ImageExtent> bmp_extent(std::string_view bytes) {
  // File header (14 bytes), then the info header: its size, then width and height as
  // int16 (a 12-byte OS/2 core header) or int32 (40 bytes or more); a negative height
  // stores the rows top-down.
  const uint32_t header = little_endian(bytes, 14, 4);
  const int count = header == 12 ? 2 : header >= 40 ? 4 : 0;
  if (count == 0 || bytes.size() < 18 + 2 * size_t(count)) return std::nullopt;
  const auto side = [&](size_t at) {
    const uint32_t raw = little_endian(bytes, at, count);
    const int64_t value = count == 2 ? int64_t{static_cast<int16_t>(raw)} : int64_t{static_cast<int32_t>(raw)};
    return static_cast<uint64_t>(value < 0 ? -value : value);
  };
  return ImageExtent{side(18), side(18 + size_t(count))};
}

std::optional<ImageExtent> pnm_extent(std::string_view bytes) {
  // "P1".."P6", then width and height in decimal, read as OpenCV's PxM decoder reads
  // them: whitespace and # comments (to a line end) before a number, and whatever one
  // byte follows its digits taken as its end ("98160\xff8160" is 98160 by 8160).
  uint64_t values[2] = {0, 0};
  size_t at = 2;
  for (uint64_t& value : values) {
    while (at < bytes.size() && !std::isdigit(static_cast<unsigned char>(bytes[at]))) {
      if (bytes[at] == '#') {
        while (at < bytes.size() && bytes[at] != '\n' && bytes[at] != '\r') ++at;
        ++at;
      } else if (std::isspace(static_cast<unsigned char>(bytes[at]))) {
        ++at;
      } else {
        return std::nullopt;  // the decoder refuses it too
      }
    }
    if (at >= bytes.size()) return std::nullopt;
    for (; at < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[at])); ++at)
      value = std::min<uint64_t>(value * 10 + static_cast<uint64_t>(bytes[at] - '0'), uint64_t{1} << 40);
    ++at;
  }
  return ImageExtent{values[0], values[1]};
}

std::optional<ImageExtent> webp_extent(std::string_view bytes) {
  // RIFF container, then one of: VP8X (24-bit width-1, height-1 at 24 and 27), VP8L
  // (signature 0x2F, then 14-bit width-1, height-1), VP8 (key frame start code, then
  // 14-bit width and height at 26 and 28).
  if (bytes.size() < 30) return std::nullopt;
  const std::string_view chunk = bytes.substr(12, 4);
  if (chunk == "VP8X")
    return ImageExtent{little_endian(bytes, 24, 3) + uint64_t{1}, little_endian(bytes, 27, 3) + uint64_t{1}};
  if (chunk == "VP8L" && static_cast<unsigned char>(bytes[20]) == 0x2F) {
    const uint32_t bits = little_endian(bytes, 21, 4);
    return ImageExtent{(bits & 0x3FFF) + uint64_t{1}, ((bits >> 14) & 0x3FFF) + uint64_t{1}};
  }
  if (chunk == "VP8 " && bytes.substr(23, 3) == "\x9D\x01\x2A")
    return ImageExtent{little_endian(bytes, 26, 2) & 0x3FFFu, little_endian(bytes, 28, 2) & 0x3FFFu};
  return std::nullopt;
}

std::optional<ImageExtent> tiff_extent(std::string_view bytes) {
  // Byte order ("II" little, "MM" big), 42, the first IFD's offset; its entries are
  // tag, type, count, value (12 bytes): ImageWidth is tag 256, ImageLength 257.
  if (bytes.size() < 8) return std::nullopt;
  const bool little = bytes[0] == 'I';
  const auto read = [&](size_t at, int count) {
    return little ? little_endian(bytes, at, count) : big_endian(bytes, at, count);
  };
  const uint64_t ifd = read(4, 4);
  if (ifd + 2 > bytes.size()) return std::nullopt;
  const uint32_t entries = read(ifd, 2);
  std::optional<uint64_t> sides[2];
  for (uint32_t i = 0; i < entries && ifd + 2 + 12 * (i + 1ull) <= bytes.size(); ++i) {
    const size_t entry = ifd + 2 + 12 * size_t{i};
    const uint32_t tag = read(entry, 2), type = read(entry + 2, 2);
    if (tag != 256 && tag != 257) continue;
    sides[tag - 256] = type == 3 ? read(entry + 8, 2) : read(entry + 8, 4);  // SHORT or LONG
  }
  if (!sides[0] || !sides[1]) return std::nullopt;
  return ImageExtent{*sides[0], *sides[1]};
}

}  // namespace

std::optional<ImageFormat> image_format_from_signature(std::string_view bytes) {
  // cv::imdecode asks its decoders in turn; where the one for these first bytes declines
  // them (OpenCV's WebP check runs libwebp over the header), it goes on to the others.
  // Those look at the first bytes too, which no other format's magic matches, but for
  // DICOM's, which looks for "DICM" at byte 128 and aborts the process on a damaged file
  // (fuzz_image, twice): bytes carrying that mark are not taken.
  if (bytes.size() >= 132 && bytes.substr(128, 4) == "DICM") return std::nullopt;
  if (starts_with(bytes, "\x89PNG\r\n\x1a\n")) return ImageFormat::png;
  if (starts_with(bytes, "\xFF\xD8\xFF")) return ImageFormat::jpeg;
  if (starts_with(bytes, "BM") && bytes.size() >= 18) return ImageFormat::bmp;
  if (bytes.size() >= 3 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6' &&
      std::isspace(static_cast<unsigned char>(bytes[2])))
    return ImageFormat::pnm;
  if (starts_with(bytes, std::string_view("II*\0", 4)) || starts_with(bytes, std::string_view("MM\0*", 4)))
    return ImageFormat::tiff;
  if (bytes.size() >= 16 && starts_with(bytes, "RIFF") && bytes.substr(8, 4) == "WEBP") return ImageFormat::webp;
  return std::nullopt;
}

std::optional<ImageExtent> image_extent_from_header(std::string_view bytes) {
  const auto format = image_format_from_signature(bytes);
  if (!format) return std::nullopt;
  switch (*format) {
    case ImageFormat::png: return png_extent(bytes);
    case ImageFormat::jpeg: return jpeg_extent(bytes);
    case ImageFormat::bmp: return bmp_extent(bytes);
    case ImageFormat::pnm: return pnm_extent(bytes);
    case ImageFormat::tiff: return tiff_extent(bytes);
    case ImageFormat::webp: return webp_extent(bytes);
  }
  return std::nullopt;
}

void check_image_bytes(std::string_view bytes, std::string_view what) {
  if (bytes.empty()) throw InputError(std::string(what) + ": cannot read the image (the file is empty)");
  if (bytes.size() > kMaxImageFileBytes)
    throw InputError(std::string(what) + ": " + std::to_string(bytes.size()) + " bytes, over the " +
                     std::to_string(kMaxImageFileBytes >> 20) + " MiB an image may have");
  // OpenCV's other decoders (DICOM, JPEG 2000, OpenEXR, Radiance, Sun raster...) are
  // not given untrusted bytes: its DICOM one aborted the process on a fuzzed file.
  if (!image_format_from_signature(bytes))
    throw InputError(std::string(what) + ": not a " + std::string(kImageFormatsTaken) +
                     " file (its first bytes match none of their signatures)");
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
