// Estimates the pose between two images with a model, through the installed library only.
//   consumer MODEL.onnx REFERENCE.png CURRENT.png
#include <iostream>

#include "vkservo/core/error.hpp"
#include "vkservo/network/onnx_import.hpp"
#include "vkservo/network/pose_output.hpp"
#include "vkservo/network/preprocess.hpp"
#include "vkservo/network/siamese_program.hpp"
#include "vkservo/runtime/context.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: consumer MODEL.onnx REFERENCE.png CURRENT.png\n";
    return 2;
  }
  try {
    vkservo::runtime::Context context;
    vkservo::network::NetworkDesc desc = vkservo::network::import_onnx(argv[1]);
    auto prepare = [&](const char* path) {
      return vkservo::network::preprocess(vkservo::network::read_image(path), desc.preprocess, desc.channels,
                                          desc.height, desc.width, path);
    };
    const auto reference = prepare(argv[2]), current = prepare(argv[3]);
    const vkservo::LabelConvention convention = desc.convention;
    vkservo::network::SiameseProgram program(context, std::move(desc));
    program.encode_reference(reference);
    const auto pose = vkservo::network::decode_pose(program.estimate(current), convention);
    const Eigen::Vector3d mm = pose.delta.translation() * 1000.0;
    std::cout << "consumer: translation_mm " << mm.x() << " " << mm.y() << " " << mm.z() << " on "
              << context.info().name << "\n";
  } catch (const vkservo::Error& error) {
    std::cerr << "consumer: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
