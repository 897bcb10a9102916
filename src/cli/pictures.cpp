// pipeclimb's forwarder of `render` and `report` to pipeclimb-pictures (see commands.h).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/common.h"

namespace pipeclimb::cli {

int RunPictures(int argc, char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path pictures = self.parent_path() / "pipeclimb-pictures";
  if (ec || self.empty()) {
    std::cerr << "pipeclimb: error: cannot find this program's own path (/proc/self/exe: "
              << ec.message() << ") to run pipeclimb-pictures for " << argv[1] << "\n";
    return kInternal;
  }
  std::vector<char*> args(argv, argv + argc);
  std::string arg0 = pictures.string();
  args[0] = arg0.data();
  args.push_back(nullptr);
  execv(arg0.c_str(), args.data());
  const int err = errno;
  std::cerr << "pipeclimb: error: cannot run " << arg0 << " for `" << argv[1]
            << "`: " << std::strerror(err)
            << " (the pictures live in pipeclimb-pictures, built next to pipeclimb)\n";
  return kInternal;
}

}  // namespace pipeclimb::cli
