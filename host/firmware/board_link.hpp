// The host's end of a board's link: the board's process (the SITL program, or the Cortex-M4F
// image under QEMU) with the link on its stdin/stdout, or any byte stream to a board that flies
// on its own (byte_stream.hpp: a serial port, a TCP bridge); frames out and in, and the boot
// handshake (hello, then each plugin's and signal's info), checked against the image the host
// built when it built one. Text frames go to a handler; acks are checked on the way.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "core/link/messages.hpp"
#include "firmware/image_build.hpp"
#include "firmware/process.hpp"

namespace gnc::firmware {

// What a board said of itself at boot.
struct BoardIdentity {
  link::Hello hello;
  std::vector<link::PluginInfo> plugins;                 // in index order
  std::vector<std::string> signal_names, signal_units;  // "<slot>.<signal>", in index order
};

// A board boots in well under a second; QEMU on a loaded machine, with an LQR design to solve
// in software double precision, may take much longer.
inline constexpr std::chrono::milliseconds board_boot_timeout{60'000};

// What the host does with the board's text and ack frames as they arrive (on_ack: by default
// a refused command throws gnc::Error).
struct LinkHandlers {
  std::function<void(const link::Text&)> on_text;
  std::function<void(const link::Ack&)> on_ack;
};

// The board sent nothing of what was awaited within the time allowed (the link is open).
struct LinkSilent : Error {
  using Error::Error;
};

// What came over the link so far.
struct LinkCounts {
  uint64_t frames = 0, bytes = 0;
  uint64_t rejected = 0;  // not COBS, too long, another version, bad CRC (link::FrameReader)
  std::chrono::steady_clock::time_point last_frame{};
};

class BoardLink {
 public:
  // Starts `image`; the board's stderr and QEMU's messages go to <log_folder>/board.log (a
  // PIL board's semihosting output to semihosting.log). Throws gnc::Error when it cannot start.
  BoardLink(const BuiltImage& image, const std::filesystem::path& log_folder, LinkHandlers handlers);
  // A board already running at the other end of `stream`.
  BoardLink(std::unique_ptr<ByteStream> stream, LinkHandlers handlers);

  template <class Message>
  void send(const Message& m) {
    uint8_t wire[link::max_wire];
    const std::size_t size = link::encode(m, wire, sizeof wire);
    if (!size) throw Error("internal error: a link frame did not fit");
    send_wire(wire, size);
  }
  // A frame already encoded (link::encode).
  void send_wire(const uint8_t* wire, std::size_t size) { stream_->write(wire, size); }

  // The next frame that is neither text nor ack (those go to the handlers). Throws LinkSilent
  // when none comes within `timeout` (naming `waiting_for`), gnc::Error when the board speaks
  // another protocol version, LinkClosed when the link closed.
  const link::Frame& next_frame(std::chrono::milliseconds timeout, const char* waiting_for);
  // The same, nullptr when none came within `timeout` (0: what has arrived).
  const link::Frame* poll(std::chrono::milliseconds timeout);
  LinkCounts counts() const;
  // The wire bytes of the frame next_frame returned last (since the delimiter before it).
  std::size_t frame_wire_bytes() const { return frame_wire_bytes_; }

  // Waits for the board's hello and lists and checks them against `image` and the scenario's
  // `plugin_count` plugins. Throws gnc::Error naming `scenario_file` and the board's own
  // reason (its last error text) when it does not boot.
  BoardIdentity boot(const BuiltImage& image, const std::filesystem::path& scenario_file,
                     std::size_t plugin_count);
  // The hello and lists as they come, all within `timeout` (after a link::Identify, or at
  // boot); frames of other types meanwhile are passed over. Throws as next_frame.
  BoardIdentity identity(std::chrono::milliseconds timeout);

  const ByteStream& stream() const { return *stream_; }

 private:
  // The next frame already received that is neither text nor ack; nullptr when none is.
  const link::Frame* take_buffered();
  // The plugin and signal lists after `id.hello`, all before `deadline`.
  void read_lists(BoardIdentity& id, std::chrono::steady_clock::time_point deadline);
  const link::Frame& next_frame_until(std::chrono::steady_clock::time_point deadline, const char* waiting_for);

  std::unique_ptr<ByteStream> stream_;
  std::filesystem::path log_;  // the board process's output, if it is one
  LinkHandlers handlers_;
  LinkCounts counts_;
  std::string boot_error_;  // the last error text before the board booted
  bool booted_ = false;
  link::FrameReader reader_;
  uint8_t buffer_[4096];
  std::size_t at_ = 0, got_ = 0;
  std::size_t wire_bytes_ = 0, frame_wire_bytes_ = 0;
};

// How a board names itself in its hello (link::BoardId), and back; nullopt for an id no board has.
link::BoardId link_id(Board board);
std::optional<Board> board_of(uint8_t link_board_id);

// The QEMU command line of a processor-in-the-loop run (exposed for the README and tests).
std::vector<std::string> qemu_command(const std::filesystem::path& elf,
                                      const std::filesystem::path& semihosting_log);

}  // namespace gnc::firmware
