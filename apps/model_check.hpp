#pragma once
// --model and its kin: a path, or the name of a shipped model (estimator/model_files.hpp),
// replaced by where it was found, so `--model paper-w025.onnx` works from any directory.
#include <CLI/CLI.hpp>

#include <string>

#include "vkservo/core/error.hpp"
#include "vkservo/estimator/model_files.hpp"

namespace vkservo::apps {

inline CLI::Validator model_file() {
  return CLI::Validator(
      [](std::string& name) -> std::string {
        try {
          name = find_model(name).string();
        } catch (const InputError& error) {
          return error.what();
        }
        return {};
      },
      "MODEL (a path, or a shipped model's name)");
}

}  // namespace vkservo::apps
