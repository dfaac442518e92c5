#pragma once
// Subcommands of the `gaitcast` tool. Each registers its options on the CLI11 app and returns
// the function to run when chosen; errors go to stderr with a non-zero exit code.
#include <CLI/CLI.hpp>
#include <functional>

namespace gaitcast::cli {

using Command = std::function<int()>;

Command add_synth(CLI::App& app);
Command add_train(CLI::App& app);
Command add_model_info(CLI::App& app);
Command add_adapt(CLI::App& app);  // offline personalization (cmd_adapt.cpp)
#ifdef GAITCAST_WITH_DDS
Command add_query(CLI::App& app);  // DDS client of the prediction service
Command add_record(CLI::App& app);  // joint_state -> training trials (cmd_record.cpp)
Command add_wait_ready(CLI::App& app);  // readiness from service_status (cmd_wait_ready.cpp)
#endif
Command add_validate(CLI::App& app);
Command add_demo_summary(CLI::App& app);  // deploy/demo's report (cmd_demo_summary.cpp)

}  // namespace gaitcast::cli
