// libFuzzer harness: network JSON -> validated network -> route. Only InputError may come out.
#include <cstdint>
#include <string>

#include "network/json_doc.h"
#include "network/network.h"
#include "network/route.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    pipeclimb::network::Route route(
        pipeclimb::network::ReadNetwork(pipeclimb::network::JsonDoc::Parse(text, "fuzz.json")));
    (void)route.At(0.5 * route.length());
    (void)route.Bounds();
  } catch (const pipeclimb::InputError&) {
  }
  return 0;
}
