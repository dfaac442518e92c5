// gaitcast: the command-line tool (training, model inspection, synthetic data, validation, ...).
#include <cstdio>
#include <exception>
#include <map>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"gaitcast: gait trajectory and event prediction (Tanghe et al.)"};
  app.require_subcommand(1);
  std::map<CLI::App*, gaitcast::cli::Command> commands;
  auto reg = [&](auto add) {
    auto before = app.get_subcommands({});
    gaitcast::cli::Command cmd = add(app);
    auto after = app.get_subcommands({});
    commands[after.back()] = std::move(cmd);
    (void)before;
  };
  reg(gaitcast::cli::add_synth);
  reg(gaitcast::cli::add_train);
  reg(gaitcast::cli::add_model_info);
  reg(gaitcast::cli::add_adapt);
#ifdef GAITCAST_WITH_DDS
  reg(gaitcast::cli::add_query);
  reg(gaitcast::cli::add_record);
  reg(gaitcast::cli::add_wait_ready);
#endif
  reg(gaitcast::cli::add_validate);
  reg(gaitcast::cli::add_demo_summary);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (auto& [sub, cmd] : commands)
      if (sub->parsed()) return cmd();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gaitcast: error: %s\n", e.what());
    return 1;
  }
  return 1;
}
