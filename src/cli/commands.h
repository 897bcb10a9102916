// One Setup<Verb> per subcommand (each in its own file). Setup registers the subcommand and
// stores the function that runs it in `*run`.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace pipeclimb::cli {

using Runner = std::function<int()>;

void SetupInfo(CLI::App& app, Runner* run);
void SetupExport(CLI::App& app, Runner* run);
void SetupPaths(CLI::App& app, Runner* run);
void SetupRobot(CLI::App& app, Runner* run);
void SetupCheck(CLI::App& app, Runner* run);
void SetupEnvelope(CLI::App& app, Runner* run);
void SetupSimulate(CLI::App& app, Runner* run);
void SetupRender(CLI::App& app, Runner* run);
void SetupReport(CLI::App& app, Runner* run);
void SetupImport(CLI::App& app, Runner* run);

}  // namespace pipeclimb::cli
