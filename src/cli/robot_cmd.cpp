// `pipeclimb robot show [--robot FILE]`: the robot (built-in MPC-III or a file merged over it) as
// a pipeclimb-robot/1 document with the source of every value.
#include <iostream>

#include "cli/commands.h"
#include "cli/common.h"
#include "records/records.h"

namespace pipeclimb::cli {

void SetupRobot(CLI::App& app, Runner* run) {
  auto robot_file = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand("robot", "Robot parameters");
  CLI::App* show = sub->add_subcommand(
      "show",
      "Print the robot (default: the built-in MPC-III) as a pipeclimb-robot/1 file, with "
      "the source of every value");
  show->add_option("--robot", *robot_file,
                   "Robot file to read (fields it omits keep the MPC-III values)");
  sub->require_subcommand(1);
  show->callback([robot_file, run] {
    *run = [robot_file] {
      robot::Robot r = LoadRobotOption(*robot_file);
      PrintJsonDocs(1, [&](JsonWriter& w, size_t) { records::WriteRobotJson(w, r); });
      return kOk;
    };
  });
}

}  // namespace pipeclimb::cli
