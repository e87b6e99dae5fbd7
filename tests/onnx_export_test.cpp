// Models as people export them from PyTorch 1.13 (tools/make_export_fixtures.py, run by
// ctest into the build tree: the published VSNet forward, every flatten form, dynamic
// batch, no constant folding, opsets 9-17, training-mode Dropout, weights as inputs or
// Constant nodes, torchvision's AlexNet layout, a crop window in the metadata): each loads
// and matches PyTorch's output on real images (the crop variant's through train.py's own
// preprocessing of the whole frames); the exports it must refuse name the node and the problem.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "golden.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/network/onnx_import.hpp"
#include "vkservo/network/siamese_program.hpp"
#include "vulkan_fixture.hpp"

namespace vkservo::testing {
namespace {

const std::string kExports = VKSERVO_EXPORT_DIR;

// "NAME<TAB>text" per line.
std::vector<std::pair<std::string, std::string>> read_list(const std::string& file) {
  std::ifstream in(kExports + "/" + file);
  std::vector<std::pair<std::string, std::string>> entries;
  std::string line;
  while (std::getline(in, line))
    if (const size_t tab = line.find('\t'); tab != std::string::npos)
      entries.emplace_back(line.substr(0, tab), line.substr(tab + 1));
  return entries;
}

class OnnxExports : public VulkanTest {};

TEST_F(OnnxExports, EveryExportLoadsAndMatchesPyTorch) {
  const auto variants = read_list("manifest.txt");
  ASSERT_GE(variants.size(), 23u) << "no manifest in " << kExports << " (ctest's onnx_exports.generate writes it)";
  for (const auto& [name, what] : variants) {
    SCOPED_TRACE(name + ": " + what);
    network::NetworkDesc desc;
    try {
      desc = network::import_onnx(kExports + "/" + name + ".onnx");
    } catch (const Error& error) {
      ADD_FAILURE() << "refused: " << error.what();
      continue;
    }
    EXPECT_EQ(desc.arm.size(), 9u);  // 6 convolutions (ReLU fused), 3 poolings
    network::SiameseProgram program(context(), desc);
    for (const GoldenPair& pair : read_golden(kExports + "/" + name + ".golden")) {
      const network::PoseVector raw = program.run_pair(prepare(desc, pair.image_a), prepare(desc, pair.image_b));
      EXPECT_LE(error_against(normalised(raw), pair.pose), kParityTolerance)
          << "got " << raw[0] << " " << raw[1] << " " << raw[2] << ", PyTorch " << pair.pose[0] << " " << pair.pose[1]
          << " " << pair.pose[2];
    }
  }
}

TEST(OnnxExportsRefused, NameTheNodeAndTheProblem) {
  const auto refused = read_list("refused.txt");
  ASSERT_GE(refused.size(), 2u);
  for (const auto& [name, message] : refused) {
    SCOPED_TRACE(name);
    try {
      network::import_onnx(kExports + "/" + name + ".onnx");
      ADD_FAILURE() << "accepted";
    } catch (const ModelError& error) {
      EXPECT_TRUE(std::regex_search(error.what(), std::regex(message))) << error.what();
      EXPECT_NE(std::string(error.what()).find("(Reshape)"), std::string::npos) << error.what();
    }
  }
}

}  // namespace
}  // namespace vkservo::testing
