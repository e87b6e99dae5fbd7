#pragma once
// The vkservo subcommands; each registers its options on the app and runs when chosen.
#include <CLI/CLI.hpp>

namespace vkservo::apps {

void add_devices_command(CLI::App& app);
void add_smoke_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_estimate_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_dataset_command(CLI::App& app);
void add_servo_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_tune_command(CLI::App& app);
void add_track_command(CLI::App& app);
void add_judge_command(CLI::App& app);
void add_manifest_command(CLI::App& app);
void add_kernels_command(CLI::App& app);

}  // namespace vkservo::apps
