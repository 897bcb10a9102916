// libFuzzer harness: network JSON -> validated network -> route. Only InputError may come out.
#include <cstdint>
#include <string>

#include "core/errors.h"
#include "network/route.h"
#include "network/spec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    pipeclimb::network::Route route(pipeclimb::network::ReadNetwork(text, "fuzz.json"));
    (void)route.At(0.5 * route.length());
    (void)route.Bounds();
  } catch (const pipeclimb::InputError&) {
  }
  return 0;
}
