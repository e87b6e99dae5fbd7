// vkservo: learned visual servoing on any Vulkan device.
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "vkservo/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"vkservo: the Siamese pose network of visual servoing, on any Vulkan device"};
  app.require_subcommand(1);
  vkservo::apps::add_devices_command(app);
  vkservo::apps::add_smoke_command(app);
  vkservo::apps::add_info_command(app);
  vkservo::apps::add_estimate_command(app);
  vkservo::apps::add_render_command(app);
  vkservo::apps::add_dataset_command(app);
  vkservo::apps::add_servo_command(app);
  vkservo::apps::add_eval_command(app);
  vkservo::apps::add_tune_command(app);
  vkservo::apps::add_track_command(app);
  vkservo::apps::add_judge_command(app);
  vkservo::apps::add_manifest_command(app);
  vkservo::apps::add_kernels_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help and --version end here too (status 0); a bad command line is status 2, as
    // for any Unix tool (CLI11's own codes run past 100).
    return app.exit(error) == 0 ? 0 : 2;
  } catch (const vkservo::Error& error) {
    std::cerr << "vkservo: " << error.what() << "\n";
    return 1;
  } catch (const std::exception& error) {
    // OpenCV, the filesystem and the standard library report bad input this way too: a
    // message and an exit status, never an abort.
    std::cerr << "vkservo: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
