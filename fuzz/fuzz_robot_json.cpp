// libFuzzer harness: robot JSON -> validated robot. Only InputError may come out.
#include <cstdint>
#include <string>

#include "core/errors.h"
#include "robot/robot.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    pipeclimb::robot::Robot r = pipeclimb::robot::ReadRobot(text, "fuzz.json");
    (void)r.BodySpeedMmS();
  } catch (const pipeclimb::InputError&) {
  }
  return 0;
}
