// libFuzzer harness: PCF text -> graph -> route -> validated network -> route. Only InputError
// may come out. The first byte picks a few import options, so the option paths are fuzzed too.
#include <cstdint>
#include <string>

#include "core/errors.h"
#include "network/route.h"
#include "pcf/pcf.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  pipeclimb::pcf::Options opt;
  if (size > 0 && data[0] == '\x01') {  // an option byte in front (seeds start with text)
    opt.pipeline = "all";
    opt.tolerance_mm = 0.01;
    opt.branches = {{30, ""}, {40, "end2"}};
    ++data;
    --size;
  }
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    pipeclimb::pcf::Import imp = pipeclimb::pcf::ImportPcf(text, "fuzz.pcf", opt);
    pipeclimb::network::Route route(imp.network);
    (void)route.length();
  } catch (const pipeclimb::InputError&) {
  }
  return 0;
}
