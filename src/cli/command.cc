#include "cli/command.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>

namespace headclone::cli {

CLI::Validator FiniteRange(double min, double max) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v) || v < min || v > max)
          return "Value " + text + " not in range [" + CLI::detail::to_string(min) + " - " +
                 CLI::detail::to_string(max) + "]";
        return std::string();
      },
      "FLOAT in [" + CLI::detail::to_string(min) + " - " + CLI::detail::to_string(max) + "]");
}

CLI::Option* AddBlendshapesOption(CLI::App* cmd, std::string* set) {
  return cmd
      ->add_option("--blendshapes", *set,
                   "Morph targets of head.glb: mpa (one per MPA) or arkit (the MPAs, the ARKit "
                   "blendshapes and the Oculus visemes; docs/animation.md)")
      ->check(CLI::IsMember({"mpa", "arkit"}))
      ->capture_default_str();
}

int Fail(const Context& ctx, const Status& status) {
  spdlog::error("{}", status.message());
  const int code = ExitCodeFor(status);
  if (ctx.flags.json) {
    std::cout
        << nlohmann::json{{"ok", false}, {"error", status.message()}, {"exit_code", code}}.dump(2)
        << "\n";
  }
  return code;
}

void PrintJson(const Context& ctx, nlohmann::json summary) {
  if (!ctx.flags.json) return;
  summary["ok"] = true;
  std::cout << summary.dump(2) << "\n";
}

}  // namespace headclone::cli
