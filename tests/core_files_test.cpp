// Files in and out (core/files.hpp, core/image_file.hpp): whole writes or none, inputs
// that are not regular files refused without blocking, image headers judged before a
// decoder allocates for them.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "vkservo/core/error.hpp"
#include "vkservo/core/files.hpp"
#include "vkservo/core/image_file.hpp"

namespace vkservo {
namespace {

namespace fs = std::filesystem;

class FilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vkservo-files-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::string read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  size_t entries() const { return static_cast<size_t>(std::distance(fs::directory_iterator(dir_), {})); }
  fs::path dir_;
};

TEST_F(FilesTest, AWriteReplacesTheWholeFileAndLeavesNoTemporary) {
  write_file_atomically(dir_ / "a.csv", "first\n");
  write_file_atomically(dir_ / "a.csv", "second, longer\n");
  EXPECT_EQ(read(dir_ / "a.csv"), "second, longer\n");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(FilesTest, AFailedWriteChangesNothing) {
  write_file_atomically(dir_ / "cache.bin", "old");
  // A file-size limit fails the write part-way, as a full disk does (EFBIG for ENOSPC).
  struct rlimit saved {};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto previous = signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = saved;
  small.rlim_cur = 1000;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  try {
    write_file_atomically(dir_ / "cache.bin", std::string(5000, 'x'));
    ADD_FAILURE() << "a write past the limit succeeded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cache.bin: File too large (nothing was changed there)"), std::string::npos)
        << e.what();
  }
  setrlimit(RLIMIT_FSIZE, &saved);
  signal(SIGXFSZ, previous);
  EXPECT_EQ(read(dir_ / "cache.bin"), "old");
  EXPECT_EQ(entries(), 1u);  // the temporary is gone too
}

TEST_F(FilesTest, ALinkAtTheTargetIsReplacedNotFollowed) {
  write_file_atomically(dir_ / "victim", "precious");
  fs::create_symlink(dir_ / "victim", dir_ / "cache.bin");
  write_file_atomically(dir_ / "cache.bin", "cache");
  EXPECT_EQ(read(dir_ / "victim"), "precious");
  EXPECT_FALSE(fs::is_symlink(dir_ / "cache.bin"));
  EXPECT_EQ(read(dir_ / "cache.bin"), "cache");
}

TEST_F(FilesTest, ADirectoryAtTheTargetIsAnErrorNamingIt) {
  fs::create_directories(dir_ / "out.csv");
  try {
    write_file_atomically(dir_ / "out.csv", "x");
    ADD_FAILURE() << "wrote over a directory";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("out.csv: Is a directory"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(dir_ / "out.csv"));
  EXPECT_EQ(entries(), 1u);
}

TEST_F(FilesTest, ReadingRefusesWhatIsNotARegularFileWithoutBlocking) {
  ASSERT_EQ(mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  fs::create_directories(dir_ / "dir");
  for (const char* name : {"fifo", "dir"}) {
    try {
      read_regular_file(dir_ / name, 1 << 20, "model");
      ADD_FAILURE() << name << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(name) + ": not a regular file"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(read_regular_file(dir_ / "missing", 1 << 20, "model"), InputError);
  write_file_atomically(dir_ / "big", std::string(3000, 'x'));
  EXPECT_EQ(read_regular_file(dir_ / "big", 3000, "record").size(), 3000u);
  try {
    read_regular_file(dir_ / "big", 2999, "record");
    ADD_FAILURE() << "read past the limit";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("3000 bytes, over the"), std::string::npos) << e.what();
  }
}

TEST_F(FilesTest, OutputDirectoriesAreNewOrEmpty) {
  EXPECT_NO_THROW(check_output_directory(dir_ / "new"));
  EXPECT_FALSE(fs::exists(dir_ / "new"));
  create_output_directory(dir_ / "new" / "deeper");
  EXPECT_TRUE(fs::is_directory(dir_ / "new" / "deeper"));
  EXPECT_NO_THROW(check_output_directory(dir_ / "new" / "deeper"));  // empty
  EXPECT_THROW(check_output_directory(dir_ / "new"), InputError);    // holds "deeper"
  write_file_atomically(dir_ / "file", "x");
  EXPECT_THROW(create_output_directory(dir_ / "file"), InputError);
}

std::string_view as_text(const std::vector<unsigned char>& bytes) {
  return std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

// Real encoders' headers, at fresh random sizes, in each format vkservo takes: the
// signature names the format and the header reader agrees with the encoder's size.
TEST_F(FilesTest, ImageHeadersGiveTheEncodedSize) {
  std::mt19937 rng(std::random_device{}());
  std::uniform_int_distribution<int> side(1, 300);
  const std::pair<const char*, ImageFormat> formats[] = {
      {".png", ImageFormat::png}, {".jpg", ImageFormat::jpeg},  {".bmp", ImageFormat::bmp},  {".ppm", ImageFormat::pnm},
      {".pgm", ImageFormat::pnm}, {".tiff", ImageFormat::tiff}, {".webp", ImageFormat::webp}};
  for (const auto& [extension, format] : formats) {
    for (int trial = 0; trial < 5; ++trial) {
      const int channels = std::string_view(extension) == ".pgm" ? 1 : 3;
      const cv::Mat image(side(rng), side(rng), CV_8UC(channels), cv::Scalar(20, 80, 140));
      std::vector<int> parameters;
      if (std::string_view(extension) == ".webp" && trial % 2 == 1)
        parameters = {cv::IMWRITE_WEBP_QUALITY, 101};  // lossless
      std::vector<unsigned char> bytes;
      ASSERT_TRUE(cv::imencode(extension, image, bytes, parameters));
      EXPECT_EQ(image_format_from_signature(as_text(bytes)), format) << extension;
      const auto extent = image_extent_from_header(as_text(bytes));
      ASSERT_TRUE(extent.has_value()) << extension;
      EXPECT_EQ(extent->width, uint64_t(image.cols)) << extension;
      EXPECT_EQ(extent->height, uint64_t(image.rows)) << extension;
    }
  }
  EXPECT_EQ(image_extent_from_header("P6 # a comment\n3\n# another\n2 255\n")->width, 3u);
  EXPECT_FALSE(image_extent_from_header("P6\n3").has_value());  // truncated: the decoder judges it
  EXPECT_FALSE(image_extent_from_header(std::string("\xFF\xD8\xFF", 3)).has_value());
}

// Formats OpenCV decodes but vkservo does not hand it (its DICOM decoder aborted the
// process on a fuzzed file): refused by name before any decoder runs.
TEST_F(FilesTest, OtherImageFormatsAreRefusedBeforeDecoding) {
  std::string dicom(128, '\xd9');  // a DICOM preamble, then its magic
  dicom += "DICM\x01\x01\x01\x02SV\x95\x95";
  // fuzz_image: a WebP header libwebp declines, then DICOM's mark (OpenCV fell through to
  // its DICOM decoder, which aborted).
  std::string webp_then_dicom = std::string("RIFF\xf4\x01\0\0WEBPVP8L\xe7\0\0\x01/BM", 23) + std::string(105, '\xff');
  webp_then_dicom += "DICM";
  webp_then_dicom += std::string(16, '\0');
  std::vector<std::string> others = {dicom,
                                     webp_then_dicom,
                                     "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n",
                                     std::string("\x59\xA6\x6A\x95", 4) + std::string(28, '\0'),  // Sun raster
                                     std::string("\x76\x2f\x31\x01", 4) + std::string(28, '\0'),  // OpenEXR
                                     "Pf\n2 2\n-1\n",
                                     "P7\nWIDTH 2\n",
                                     "plain text"};
  for (const char* extension : {".jp2", ".exr", ".hdr", ".ras"}) {
    std::vector<unsigned char> bytes;
    const cv::Mat image = std::string_view(extension) == ".exr" ? cv::Mat(64, 64, CV_32FC3, cv::Scalar(0.5))
                                                                : cv::Mat(64, 64, CV_8UC3, cv::Scalar(9));
    ASSERT_TRUE(cv::imencode(extension, image, bytes)) << extension;
    others.emplace_back(as_text(bytes));
  }
  for (const std::string& bytes : others) {
    EXPECT_FALSE(image_format_from_signature(bytes).has_value()) << bytes.substr(0, 12);
    try {
      check_image_bytes(bytes, "frame.dcm");
      ADD_FAILURE() << bytes.substr(0, 12) << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("frame.dcm: not a PNG, JPEG, BMP"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(check_image_bytes("", "empty.png"), InputError);
}

TEST_F(FilesTest, BmpAndPnmHeadersClaimingTooManyPixelsAreRefused) {
  std::vector<unsigned char> bmp;
  ASSERT_TRUE(cv::imencode(".bmp", cv::Mat(4, 4, CV_8UC3, cv::Scalar(7)), bmp));
  bmp[22] = 0x00, bmp[23] = 0x00, bmp[24] = 0x00, bmp[25] = 0x80;  // height INT32_MIN, stored top-down
  EXPECT_THROW(check_image_bytes(as_text(bmp), "huge.bmp"), InputError);
  EXPECT_THROW(check_image_bytes("P5\n20000 10\n255\n", "huge.pgm"), InputError);
  EXPECT_THROW(check_image_bytes("P5 99999999999999999999999 1 255\n", "huge.pgm"), InputError);
  // fuzz_image: OpenCV takes any one byte after a number as its end (98160 x 8160)
  EXPECT_THROW(check_image_bytes("P6\n98160\xff"
                                 "8160\xff"
                                 "8160\xff\xd8\xff"
                                 "3020",
                                 "huge.ppm"),
               InputError);
  EXPECT_NO_THROW(check_image_bytes("P5\n16384 10\n255\n", "wide.pgm"));
}

TEST_F(FilesTest, AnImageClaimingTooManyPixelsIsRefusedBeforeDecoding) {
  std::vector<unsigned char> png;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat(4, 4, CV_8UC1, cv::Scalar(7)), png));
  // IHDR width and height (big-endian at 16 and 20): 2^31 x 2^31 (OpenCV throws past
  // 2^30 pixels), then 20000 x 10 (OpenCV would decode 200 000 pixels).
  for (const auto& [width, height] : {std::pair<uint32_t, uint32_t>{1u << 31, 1u << 31}, {20000, 10}}) {
    for (int i = 0; i < 4; ++i) {
      png[16 + i] = static_cast<unsigned char>(width >> (24 - 8 * i));
      png[20 + i] = static_cast<unsigned char>(height >> (24 - 8 * i));
    }
    write_file_atomically(dir_ / "huge.png", std::string_view(reinterpret_cast<char*>(png.data()), png.size()));
    try {
      read_image_file(dir_ / "huge.png");
      ADD_FAILURE() << width << "x" << height << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("claims " + std::to_string(width) + "x" + std::to_string(height)),
                std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace vkservo
