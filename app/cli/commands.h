#pragma once
// Subcommands of the `hoi` command line. Each registers its options on the app and returns the
// function that runs it; InputError escaping a command becomes exit code 2 in main().
#include <CLI/CLI.hpp>
#include <functional>

namespace hoi::cli {

using CommandRunner = std::function<int()>;

CommandRunner registerInfoCommand(CLI::App& app);
CommandRunner registerSynthCommand(CLI::App& app);
CommandRunner registerRunCommand(CLI::App& app);
CommandRunner registerEvalCommand(CLI::App& app);
CommandRunner registerParamsCommand(CLI::App& app);
CommandRunner registerLabelsCommand(CLI::App& app);
CommandRunner registerBenchCommand(CLI::App& app);
CommandRunner registerCalibrateHandCommand(CLI::App& app);
CommandRunner registerLearnPosePriorCommand(CLI::App& app);
CommandRunner registerConvertCommand(CLI::App& app);

// Exit codes of the CLI.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInputError = 2;  // bad input the user can fix (message names it)
inline constexpr int kExitInternalError = 3;

}  // namespace hoi::cli
