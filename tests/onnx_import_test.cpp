// ONNX models exported from PyTorch (tools/make_fixtures.py) against PyTorch's own
// outputs, against OpenCV DNN as a second implementation, and malformed files.
#include <gtest/gtest.h>

#include <cstring>

#include <onnx/onnx_pb.h>
#include <limits>

#include <fstream>
#include <opencv2/dnn.hpp>
#include <tuple>

#include "cpu_network.hpp"
#include "golden.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/network/onnx_import.hpp"
#include "vkservo/network/pose_output.hpp"
#include "vkservo/network/preprocess.hpp"
#include "vkservo/network/siamese_program.hpp"
#include "vulkan_fixture.hpp"

namespace vkservo::testing {
namespace {

using network::NetworkDesc;

class GoldenParity : public VulkanTest, public ::testing::WithParamInterface<std::pair<const char*, const char*>> {};

TEST_P(GoldenParity, MatchesPyTorch) {
  const auto [model, golden] = GetParam();
  const NetworkDesc desc = network::import_onnx(fixture(model));
  network::SiameseProgram program(context(), desc);
  for (const GoldenPair& pair : read_golden(fixture(golden))) {
    const auto a = prepare(desc, pair.image_a), b = prepare(desc, pair.image_b);
    const network::PoseVector raw = program.run_pair(a, b);
    EXPECT_LE(error_against(normalised(raw), pair.pose), kParityTolerance)
        << model << ": got " << raw[0] << " " << raw[1] << " " << raw[2] << ", expected " << pair.pose[0] << " "
        << pair.pose[1] << " " << pair.pose[2];
    program.encode_reference(a);
    const network::PoseVector cached = program.estimate(b);
    EXPECT_LE(reference::relative_error(cached, std::vector<double>(raw.begin(), raw.end())), 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, GoldenParity,
                         ::testing::Values(std::pair{"paper_small.onnx", "paper_small.golden"},
                                           std::pair{"paper_small_torchlrn.onnx", "paper_small.golden"},
                                           std::pair{"vsnet_small.onnx", "vsnet_small.golden"}),
                         [](const auto& info) {
                           std::string name = info.param.first;
                           return name.substr(0, name.find('.'));
                         });

TEST(OnnxImport, ReadsTheArchitectureAndMetadata) {
  const NetworkDesc paper = network::import_onnx(fixture("paper_small.onnx"));
  EXPECT_EQ(paper.architecture, "paper");
  EXPECT_EQ(paper.height, 227u);
  EXPECT_EQ(paper.arm.size(), 11u);  // 5 conv, 2 LRN, 3 pools, the reduction (ReLUs fused)
  EXPECT_EQ(paper.head.size(), 8u);
  EXPECT_EQ(paper.preprocess.scale, network::PreprocessSpec::Scale::caffe_mean);
  EXPECT_FALSE(paper.preprocess.rgb);
  EXPECT_FALSE(paper.features_b_first);
  const auto* conv2 = std::get_if<network::Conv2dParams>(&paper.arm[3].params);
  ASSERT_NE(conv2, nullptr);
  EXPECT_EQ(conv2->groups, 2u);
  EXPECT_TRUE(conv2->relu);
  const NetworkDesc torch_lrn = network::import_onnx(fixture("paper_small_torchlrn.onnx"));
  ASSERT_EQ(torch_lrn.arm.size(), paper.arm.size());
  const auto* lrn = std::get_if<network::LrnParams>(&torch_lrn.arm[1].params);
  ASSERT_NE(lrn, nullptr);
  EXPECT_EQ(lrn->size, 5u);
  EXPECT_FLOAT_EQ(lrn->alpha, 1e-4f);
  EXPECT_FLOAT_EQ(lrn->beta, 0.75f);
  const NetworkDesc vsnet = network::import_onnx(fixture("vsnet_small.onnx"));
  EXPECT_EQ(vsnet.preprocess.scale, network::PreprocessSpec::Scale::unit);
  EXPECT_TRUE(vsnet.preprocess.rgb);
  EXPECT_EQ(vsnet.width, 160u);
}

// OpenCV DNN reads the same files: a second implementation that must agree with
// vkservo. (It cannot import PyTorch's ~30-node LocalResponseNorm, so the _torchlrn
// variant is left out; its weights are those of paper_small.)
class OpenCvDnn : public VulkanTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(OpenCvDnn, AgreesWithVkservo) {
  const NetworkDesc desc = network::import_onnx(fixture(GetParam()));
  network::SiameseProgram program(context(), desc);
  cv::dnn::Net net = cv::dnn::readNetFromONNX(fixture(GetParam()));
  const int shape[] = {1, static_cast<int>(desc.channels), static_cast<int>(desc.height), static_cast<int>(desc.width)};
  cv::RNG rng(seed());
  for (int trial = 0; trial < 2; ++trial) {
    cv::Mat image_a(static_cast<int>(desc.height), static_cast<int>(desc.width), CV_8UC3);
    cv::Mat image_b = image_a.clone();
    rng.fill(image_a, cv::RNG::UNIFORM, 0, 256);
    rng.fill(image_b, cv::RNG::UNIFORM, 0, 256);
    std::vector<float> a = prepare(desc, image_a), b = prepare(desc, image_b);
    net.setInput(cv::Mat(4, shape, CV_32F, a.data()), "image_a");
    net.setInput(cv::Mat(4, shape, CV_32F, b.data()), "image_b");
    const cv::Mat out = net.forward();
    ASSERT_EQ(out.total(), 7u);
    std::array<float, 7> expected;
    std::memcpy(expected.data(), out.ptr<float>(), sizeof expected);
    EXPECT_LE(error_against(normalised(program.run_pair(a, b)), expected), kParityTolerance);
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, OpenCvDnn, ::testing::Values("paper_small.onnx", "vsnet_small.onnx"),
                         [](const auto& info) {
                           std::string name = info.param;
                           return name.substr(0, name.find('.'));
                         });

// ---- malformed models

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string expect_model_error(const std::string& bytes, const std::string& needle) {
  try {
    network::import_onnx_bytes(bytes, "test.onnx");
  } catch (const ModelError& error) {
    EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("test.onnx"), std::string::npos) << error.what();
    return error.what();
  }
  ADD_FAILURE() << "no ModelError (expected one about '" << needle << "')";
  return {};
}

onnx::ModelProto load_fixture(const std::string& name) {
  onnx::ModelProto model;
  EXPECT_TRUE(model.ParseFromString(file_bytes(fixture(name))));
  return model;
}

// The file is parsed as it is read and each weight's payload freed as it is copied out:
// the network must be exactly the one the bytes in memory give.
TEST(OnnxImport, TheFileParsedAsItIsReadGivesTheNetworkItsBytesGive) {
  for (const char* name : {"paper_small.onnx", "vsnet_small.onnx"}) {
    const NetworkDesc from_file = network::import_onnx(fixture(name));
    const NetworkDesc from_bytes = network::import_onnx_bytes(file_bytes(fixture(name)), name);
    ASSERT_EQ(from_file.arm.size(), from_bytes.arm.size()) << name;
    ASSERT_EQ(from_file.head.size(), from_bytes.head.size()) << name;
    for (auto layers : {&NetworkDesc::arm, &NetworkDesc::head})
      for (size_t i = 0; i < (from_file.*layers).size(); ++i) {
        const network::LayerDesc& f = (from_file.*layers)[i];
        const network::LayerDesc& b = (from_bytes.*layers)[i];
        EXPECT_EQ(f.name, b.name);
        EXPECT_EQ(f.weight, b.weight) << name << " " << f.name;
        EXPECT_EQ(f.bias, b.bias) << name << " " << f.name;
        EXPECT_FALSE(f.weight.empty() && !std::holds_alternative<network::LrnParams>(f.params) &&
                     !std::holds_alternative<network::MaxPool2dParams>(f.params))
            << f.name;
      }
  }
}

TEST(OnnxErrors, MissingEmptyTruncatedAndCorruptFiles) {
  EXPECT_THROW(network::import_onnx("/nonexistent/model.onnx"), ModelError);
  // Not regular files: refused at once instead of read until memory runs out.
  for (const char* special : {"/dev/zero", "/tmp"}) {
    try {
      network::import_onnx(special);
      ADD_FAILURE() << special << " was read as a model";
    } catch (const ModelError& error) {
      EXPECT_NE(std::string(error.what()).find(std::string(special) + ": not a regular file"), std::string::npos)
          << error.what();
    }
  }
  expect_model_error("", "empty");
  const std::string bytes = file_bytes(fixture("paper_small.onnx"));
  ASSERT_GT(bytes.size(), 1000u);
  expect_model_error(bytes.substr(0, bytes.size() / 2), "test.onnx");
  std::string corrupt = bytes;
  for (size_t i = 0; i < 64; ++i) corrupt[i] = static_cast<char>(0xff - i);
  expect_model_error(corrupt, "test.onnx");
  expect_model_error(std::string(5000, 'x'), "test.onnx");
}

TEST(OnnxImport, ACropWindowInTheMetadataIsReadAndABadOneNamed) {
  onnx::ModelProto model = load_fixture("paper_small.onnx");
  auto* entry = model.add_metadata_props();
  entry->set_key("vkservo.crop");
  entry->set_value("0.109375,0.1,0.5,0.75");
  const NetworkDesc desc = network::import_onnx_bytes(model.SerializeAsString(), "test.onnx");
  ASSERT_TRUE(desc.preprocess.crop.has_value());
  EXPECT_EQ(desc.preprocess.crop->x, 0.109375);
  EXPECT_EQ(desc.preprocess.crop->y, 0.1);
  EXPECT_EQ(desc.preprocess.crop->width, 0.5);
  EXPECT_EQ(desc.preprocess.crop->height, 0.75);
  EXPECT_EQ(desc.preprocess.scale, network::PreprocessSpec::Scale::caffe_mean);  // the rest kept
  EXPECT_FALSE(network::import_onnx(fixture("paper_small.onnx")).preprocess.crop.has_value());
  for (const char* bad : {"0.5,0.5,0.6,0.1", "0,0,1", "0,0,1,1,1", "a,b,c,d", "nan,0,1,1", "0,0,0,1"}) {
    entry->set_value(bad);
    const std::string said = expect_model_error(model.SerializeAsString(), "vkservo.crop");
    EXPECT_NE(said.find(bad), std::string::npos) << said;
  }
}

TEST(OnnxErrors, ArmsWithDifferentAttributesNameTheFirstDifference) {
  onnx::ModelProto model = load_fixture("paper_small.onnx");
  // The second Conv node of the graph belongs to the first arm; find the second arm's
  // first Conv (after the first Flatten) and change its stride.
  bool second_arm = false;
  for (auto& node : *model.mutable_graph()->mutable_node()) {
    if (node.op_type() == "Flatten") second_arm = true;
    if (second_arm && node.op_type() == "Conv") {
      for (auto& attribute : *node.mutable_attribute())
        if (attribute.name() == "strides") attribute.set_ints(0, 3);
      break;
    }
  }
  const std::string message = expect_model_error(model.SerializeAsString(), "differ first at");
  EXPECT_NE(message.find("Conv"), std::string::npos) << message;
}

TEST(OnnxErrors, ArmsWithDifferentWeightsAreRefused) {
  onnx::ModelProto model = load_fixture("paper_small.onnx");
  auto* graph = model.mutable_graph();
  // A copy of conv1's weight with one value changed, used by the second arm only.
  const onnx::TensorProto* original = nullptr;
  for (const auto& t : graph->initializer())
    if (t.name() == "arm.0.weight") original = &t;
  ASSERT_NE(original, nullptr);
  onnx::TensorProto changed = *original;
  changed.set_name("arm.0.weight.other");
  std::string raw = changed.raw_data();
  raw[0] ^= 0x40;
  changed.set_raw_data(raw);
  *graph->add_initializer() = changed;
  bool second_arm = false;
  for (auto& node : *graph->mutable_node()) {
    if (node.op_type() == "Flatten") second_arm = true;
    if (second_arm && node.op_type() == "Conv") {
      node.set_input(1, "arm.0.weight.other");
      break;
    }
  }
  expect_model_error(model.SerializeAsString(), "different weights");
}

TEST(OnnxErrors, UnsupportedOpsNameTheNodeAndWhatIsSupported) {
  onnx::ModelProto model = load_fixture("vsnet_small.onnx");
  for (auto& node : *model.mutable_graph()->mutable_node())
    if (node.op_type() == "Relu") node.set_op_type("Sigmoid");
  const std::string message = expect_model_error(model.SerializeAsString(), "Sigmoid");
  EXPECT_NE(message.find("supported"), std::string::npos) << message;
}

// An op the head does not map between two dense layers ends the head there: the error
// names that op, not the pose's 7 outputs the dense layer before it lacks.
TEST(OnnxErrors, AnUnsupportedOpInTheHeadIsNamedBeforeTheOutputCount) {
  onnx::ModelProto model = load_fixture("paper_small.onnx");
  std::vector<int> relus;
  for (int i = 0; i < model.graph().node_size(); ++i)
    if (model.graph().node(i).op_type() == "Relu") relus.push_back(i);
  ASSERT_FALSE(relus.empty());
  model.mutable_graph()->mutable_node(relus.back())->set_op_type("Softmax");  // the head's last ReLU
  const std::string message = expect_model_error(model.SerializeAsString(), "Softmax");
  EXPECT_NE(message.find("is not supported"), std::string::npos) << message;
  EXPECT_EQ(message.find("a pose needs 7"), std::string::npos) << message;
}

TEST(OnnxErrors, AModelWithOneImageInputIsRefused) {
  onnx::ModelProto model = load_fixture("vsnet_small.onnx");
  auto* graph = model.mutable_graph();
  graph->mutable_input()->DeleteSubrange(1, 1);
  expect_model_error(model.SerializeAsString(), "test.onnx");
}

TEST(OnnxErrors, AWeightWithTooFewBytesIsRefused) {
  onnx::ModelProto model = load_fixture("vsnet_small.onnx");
  for (auto& t : *model.mutable_graph()->mutable_initializer())
    if (t.name() == "arm.0.weight") t.set_raw_data(t.raw_data().substr(0, 100));
  expect_model_error(model.SerializeAsString(), "arm.0.weight");
}

// ---- values that would wrap, truncate or overflow (issue 17): refused naming the value

// Sets attribute `name` of the first node of `op` (every arm's, where `all`) to `ints`.
void set_ints(onnx::ModelProto& model, const std::string& op, const std::string& name, std::vector<int64_t> ints,
              bool all = true) {
  for (auto& node : *model.mutable_graph()->mutable_node()) {
    if (node.op_type() != op) continue;
    onnx::AttributeProto* attribute = nullptr;
    for (auto& a : *node.mutable_attribute())
      if (a.name() == name) attribute = &a;
    if (!attribute) {
      attribute = node.add_attribute();
      attribute->set_name(name);
    }
    attribute->clear_ints();
    if (ints.size() == 1 && (name == "group" || name == "size")) {
      attribute->set_type(onnx::AttributeProto::INT);
      attribute->set_i(ints[0]);
    } else {
      attribute->set_type(onnx::AttributeProto::INTS);
      for (int64_t v : ints) attribute->add_ints(v);
    }
    if (!all) break;
  }
}

TEST(OnnxBounds, AWeightWithNegativeDimensionsIsRefusedBeforeAnyCopy) {
  onnx::ModelProto model = load_fixture("vsnet_small.onnx");
  bool changed = false;
  for (auto& t : *model.mutable_graph()->mutable_initializer())
    if (t.dims_size() == 2 && !changed) {  // a dense weight: same element count, both dims negative
      t.set_dims(0, -t.dims(0));
      t.set_dims(1, -t.dims(1));
      changed = true;
    }
  ASSERT_TRUE(changed);
  expect_model_error(model.SerializeAsString(), "negative dimension");
}

TEST(OnnxBounds, AttributesOfTheWrongLengthOrPastUint32AreRefusedNamingThem) {
  {
    onnx::ModelProto model = load_fixture("paper_small.onnx");
    set_ints(model, "Conv", "strides", {2});
    expect_model_error(model.SerializeAsString(), "attribute 'strides' has 1 values; a 2-D op takes 2");
  }
  {
    onnx::ModelProto model = load_fixture("paper_small.onnx");
    set_ints(model, "Conv", "strides", {(int64_t{1} << 32) + 4, 4});
    expect_model_error(model.SerializeAsString(), "strides[0] = 4294967300 is outside [1, 4294967295]");
  }
  {
    onnx::ModelProto model = load_fixture("paper_small.onnx");
    set_ints(model, "Conv", "group", {(int64_t{1} << 32) + 1});
    expect_model_error(model.SerializeAsString(), "group = 4294967297 is outside");
  }
  {
    onnx::ModelProto model = load_fixture("paper_small.onnx");
    set_ints(model, "Conv", "pads", {0, 0, -1, 0});
    expect_model_error(model.SerializeAsString(), "pads[2] = -1 is outside [0,");
  }
  {
    onnx::ModelProto model = load_fixture("paper_small.onnx");
    set_ints(model, "LRN", "size", {-1});
    expect_model_error(model.SerializeAsString(), "size = -1 is outside [1,");
  }
  {
    onnx::ModelProto model = load_fixture("paper_small.onnx");
    set_ints(model, "MaxPool", "strides", {1, 2, 3});
    expect_model_error(model.SerializeAsString(), "attribute 'strides' has 3 values");
  }
}

// What a hostile probe found taken silently: strides that make the arm's output vanish
// (then the tuner ran on it), an opset from the future, ceil_mode 7, a batch of 0 and
// metadata the importer does not read or that contradicts the graph.
TEST(OnnxBounds, TheWholeNetworkAndItsMetadataAreCheckedAtImport) {
  {
    onnx::ModelProto model = load_fixture("paper_small.onnx");
    set_ints(model, "Conv", "strides", {2147483647, 2147483647});
    expect_model_error(model.SerializeAsString(), "does not fit the input");
  }
  {
    onnx::ModelProto model = load_fixture("paper_small.onnx");
    for (auto& opset : *model.mutable_opset_import())
      if (opset.domain().empty()) opset.set_version(999);
    expect_model_error(model.SerializeAsString(), "opset 999");
  }
  {
    onnx::ModelProto model = load_fixture("paper_small.onnx");
    for (auto& node : *model.mutable_graph()->mutable_node())
      if (node.op_type() == "MaxPool") {
        onnx::AttributeProto* a = nullptr;
        for (auto& attribute : *node.mutable_attribute())
          if (attribute.name() == "ceil_mode") a = &attribute;
        if (!a) a = node.add_attribute();
        a->set_name("ceil_mode");
        a->set_type(onnx::AttributeProto::INT);
        a->set_i(7);
      }
    expect_model_error(model.SerializeAsString(), "ceil_mode=7 is not 0 or 1");
  }
  {
    onnx::ModelProto model = load_fixture("paper_small.onnx");
    for (auto& input : *model.mutable_graph()->mutable_input())
      if (input.type().tensor_type().shape().dim_size() == 4)
        input.mutable_type()->mutable_tensor_type()->mutable_shape()->mutable_dim(0)->set_dim_value(0);
    expect_model_error(model.SerializeAsString(), "has a batch of 0");
  }
  for (const auto& [key, value, said] :
       {std::tuple<std::string, std::string, std::string>{"vkservo.input_height", "-5", "does not match the graph"},
        {"vkservo.quaternion_order", "xyzw", "is not wxyz"},
        {"vkservo.inptu_width", "227", "vkservo.inptu_width is not one vkservo reads"}}) {
    onnx::ModelProto model = load_fixture("paper_small.onnx");
    onnx::StringStringEntryProto* entry = nullptr;
    for (auto& e : *model.mutable_metadata_props())
      if (e.key() == key) entry = &e;
    if (!entry) entry = model.add_metadata_props();
    entry->set_key(key);
    entry->set_value(value);
    expect_model_error(model.SerializeAsString(), said);
  }
}

TEST(OnnxBounds, AnImageInputPastTheSizeLimitIsRefusedBeforeAnythingIsPlanned) {
  onnx::ModelProto model = load_fixture("paper_small.onnx");
  for (auto& input : *model.mutable_graph()->mutable_input())
    if (input.type().tensor_type().shape().dim_size() == 4)
      input.mutable_type()->mutable_tensor_type()->mutable_shape()->mutable_dim(2)->set_dim_value((int64_t{1} << 32) +
                                                                                                  227);
  expect_model_error(model.SerializeAsString(), "rows; at most 16384 are supported");
}

TEST(OnnxBounds, AGemmWithANonFiniteAlphaIsRefused) {
  onnx::ModelProto model = load_fixture("paper_small.onnx");
  bool changed = false;
  for (auto& node : *model.mutable_graph()->mutable_node())
    if (node.op_type() == "Gemm" && !changed) {
      onnx::AttributeProto* alpha = nullptr;
      for (auto& a : *node.mutable_attribute())
        if (a.name() == "alpha") alpha = &a;
      if (!alpha) alpha = node.add_attribute();
      alpha->set_name("alpha");
      alpha->set_type(onnx::AttributeProto::FLOAT);
      alpha->set_f(std::numeric_limits<float>::quiet_NaN());
      changed = true;
    }
  ASSERT_TRUE(changed);
  expect_model_error(model.SerializeAsString(), "alpha and beta must be finite");
}

// Puts `value` into element `index` of the weight of the first node of `op`.
void poison_weight(onnx::ModelProto& model, const std::string& op, size_t index, float value) {
  std::string weight;
  for (const auto& node : model.graph().node())
    if (node.op_type() == op && weight.empty()) weight = node.input(1);
  for (auto& tensor : *model.mutable_graph()->mutable_initializer()) {
    if (tensor.name() != weight) continue;
    if (!tensor.raw_data().empty()) {
      ASSERT_LT(index * sizeof(float), tensor.raw_data().size());
      std::memcpy(tensor.mutable_raw_data()->data() + index * sizeof(float), &value, sizeof(float));
    } else {
      ASSERT_LT(int(index), tensor.float_data_size());
      tensor.set_float_data(int(index), value);
    }
    return;
  }
  FAIL() << "no initializer for the weight of " << op;
}

// A NaN weight was reported as "the arms differ" (NaN != NaN); an infinite one ran.
TEST(OnnxBounds, ANonFiniteWeightIsRefusedNamingTheLayerAndElement) {
  {
    onnx::ModelProto model = load_fixture("paper_small.onnx");
    poison_weight(model, "Conv", 5, std::numeric_limits<float>::quiet_NaN());
    expect_model_error(model.SerializeAsString(),
                       "weight holds nan at element 5 (every weight must be a finite number)");
  }
  {
    onnx::ModelProto model = load_fixture("paper_small.onnx");
    poison_weight(model, "Gemm", 17, -std::numeric_limits<float>::infinity());
    expect_model_error(model.SerializeAsString(), "weight holds -inf at element 17");
  }
}

}  // namespace
}  // namespace vkservo::testing
