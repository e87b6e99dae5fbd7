#pragma once
// Where a model is found, so that `--model paper-w025.onnx` (or EstimatorOptions::model)
// works from any directory: a path that exists is taken as it is; a bare file name that
// does not is looked up among the shipped models, in order:
//   $VKSERVO_MODEL_DIR; share/vkservo/models beside the running program (<prefix>/bin/..);
//   the install prefix's share/vkservo/models; the source tree's models/ (a build tree).
#include <filesystem>
#include <string>
#include <vector>

namespace vkservo {

std::vector<std::filesystem::path> model_directories();

// InputError naming the model and every place looked in when it is found nowhere.
std::filesystem::path find_model(const std::string& name);

}  // namespace vkservo
