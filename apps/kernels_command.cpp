// `vkservo kernels`: every kernel variant this build has, from its descriptor
// (network/kernel_variants.hpp); `--markdown` prints docs/reference.md's table.
#include <iomanip>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "vkservo/network/kernel_variants.hpp"

namespace vkservo::apps {

void add_kernels_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("kernels", "List the kernel variants of this build: op, shader, needs, tile");
  auto markdown = std::make_shared<bool>(false);
  command->add_flag("--markdown", *markdown, "as the table of docs/reference.md");
  command->callback([markdown] {
    if (*markdown) {
      std::cout << network::variant_table_markdown();
      return;
    }
    for (const network::KernelVariant& v : network::kernel_variants())
      std::cout << std::left << std::setw(10) << network::name(v.op) << std::setw(10) << v.name << std::setw(17)
                << v.shader << std::setw(22) << network::tile_text(v) << v.summary << "\n";
  });
}

}  // namespace vkservo::apps
