// A misbehaving board for the host's side of the link (board_computer_test.cpp): it speaks the
// protocol on stdin/stdout as the SITL image does (the host starts it as it starts an image,
// without arguments, so it is told what to do in GNC_FAKE_BOARD="<image id, hex> <plugins>
// <mode>"), but with mode
//   flood   sends 1000 warning texts from plugin 0 before each motor frame;
//   poison  answers each sensor frame with a motor frame whose motor thrust is NaN.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/link/messages.hpp"

using namespace gnc;

namespace {

template <class M>
void send(const M& message) {
  uint8_t wire[link::max_wire];
  const std::size_t size = link::encode(message, wire, sizeof wire);
  for (std::size_t at = 0; at < size;) {
    const ssize_t n = ::write(STDOUT_FILENO, wire + at, size - at);
    if (n <= 0) std::exit(0);
    at += std::size_t(n);
  }
}

}  // namespace

int main() {
  const char* config = std::getenv("GNC_FAKE_BOARD");
  unsigned image_id = 0, plugins = 0;
  char mode[16] = "";
  if (!config || std::sscanf(config, "%x %u %15s", &image_id, &plugins, mode) != 3) {
    std::fprintf(stderr, "fake_board: set GNC_FAKE_BOARD=\"<image id> <plugins> flood|poison\"\n");
    return 2;
  }
  const bool flood = std::string(mode) == "flood";
  link::Hello hello;
  hello.board = uint8_t(link::BoardId::sitl);
  hello.state = flight::FirmwareState::boot;
  hello.image_id = image_id;
  hello.plugin_count = uint8_t(plugins);
  hello.rate_hz = 119.0f;
  send(hello);
  for (uint8_t p = 0; p < hello.plugin_count; ++p) {
    link::PluginInfo info;
    info.index = p;
    std::snprintf(info.slot, sizeof info.slot, "slot%u", unsigned(p));
    std::snprintf(info.id, sizeof info.id, "fake.%u", unsigned(p));
    send(info);
  }
  link::FrameReader reader;
  uint8_t bytes[256];
  for (;;) {
    const ssize_t n = ::read(STDIN_FILENO, bytes, sizeof bytes);
    if (n <= 0) return 0;
    for (ssize_t i = 0; i < n; ++i) {
      if (!reader.push(bytes[i])) continue;
      const link::Frame& f = reader.frame();
      link::SensorFrame sensors;
      if (f.type == link::Type::start) send(link::Ack{link::Type::start, link::ack_status::accepted});
      if (!link::decode(f, sensors)) continue;
      link::MotorFrame motors;
      motors.tick = sensors.tick;
      motors.state = flight::FirmwareState::calibrating;
      for (uint16_t& p : motors.pulse_us) p = 1000;
      if (flood) {
        link::Text text;
        text.level = GNC_LOG_WARNING;
        text.plugin = 0;
        for (int k = 0; k < 1000; ++k) {
          std::snprintf(text.text, sizeof text.text, "warning %d of tick %u", k, unsigned(sensors.tick));
          send(text);
        }
      } else {
        motors.motor_thrust_N[1] = std::nanf("");
      }
      send(motors);
    }
  }
}
