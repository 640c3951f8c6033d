#include "firmware/board_link.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fstream>

#include "common/error.hpp"

namespace gnc::firmware {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::vector<std::string> qemu_command(const fs::path& elf, const fs::path& semihosting_log) {
  // -icount shift=0: one instruction per virtual nanosecond, deterministic, so the board's
  // timer counts instructions. The UART is the link, on QEMU's stdin/stdout; semihosting
  // output (fault reasons) goes to a file so it never mixes with the link.
  return {"qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none",
          "-serial", "stdio", "-icount", "shift=0",
          "-chardev", "file,id=semihosting,path=" + semihosting_log.string(),
          "-semihosting-config", "enable=on,target=native,chardev=semihosting",
          "-kernel", elf.string()};
}

namespace {

LinkHandlers with_defaults(LinkHandlers handlers) {
  if (!handlers.on_text) handlers.on_text = [](const link::Text&) {};
  if (!handlers.on_ack)
    handlers.on_ack = [](const link::Ack& ack) {
      if (ack.status != link::ack_status::accepted)
        throw Error(fmt::format("the board refused command 0x{:02x} (status {})", unsigned(ack.command), ack.status));
    };
  return handlers;
}

}  // namespace

link::BoardId link_id(Board board) {
  switch (board) {
    case Board::sitl: return link::BoardId::sitl;
    case Board::qemu_an386: return link::BoardId::qemu_an386;
    case Board::nano33ble: return link::BoardId::nano33ble;
  }
  return link::BoardId::sitl;
}

std::optional<Board> board_of(uint8_t id) {
  for (Board b : {Board::sitl, Board::qemu_an386, Board::nano33ble})
    if (uint8_t(link_id(b)) == id) return b;
  return std::nullopt;
}

BoardLink::BoardLink(std::unique_ptr<ByteStream> stream, LinkHandlers handlers)
    : stream_(std::move(stream)), handlers_(with_defaults(std::move(handlers))) {}

BoardLink::BoardLink(const BuiltImage& image, const fs::path& logs, LinkHandlers handlers)
    : handlers_(with_defaults(std::move(handlers))) {
  std::error_code ec;
  fs::create_directories(logs, ec);
  log_ = logs / "board.log";
  std::ofstream(log_, std::ios::trunc);
  if (image.board == Board::sitl) {
    stream_ = std::make_unique<ChildProcess>(std::vector<std::string>{image.executable.string()}, log_);
  } else {
    if (find_program("qemu-system-arm").empty())
      throw Error("'qemu-system-arm' is not on PATH; processor-in-the-loop needs it: install "
                  "qemu-system-arm (third_party/setup.sh installs everything gnclab needs)");
    stream_ = std::make_unique<ChildProcess>(qemu_command(image.executable, logs / "semihosting.log"), log_);
  }
}

const link::Frame* BoardLink::take_buffered() {
  while (at_ < got_) {
    ++wire_bytes_;
    if (!reader_.push(buffer_[at_++])) continue;
    frame_wire_bytes_ = wire_bytes_;
    wire_bytes_ = 0;
    ++counts_.frames;
    counts_.last_frame = std::chrono::steady_clock::now();
    const link::Frame& f = reader_.frame();
    if (f.type == link::Type::text) {
      link::Text text;
      if (link::decode(f, text)) {
        if (text.level == GNC_LOG_ERROR && !booted_) boot_error_ = text.text;
        handlers_.on_text(text);
        continue;
      }
    } else if (f.type == link::Type::ack) {
      link::Ack ack;
      if (link::decode(f, ack)) {
        handlers_.on_ack(ack);
        continue;
      }
    }
    return &f;  // (a text or ack that does not decode is the caller's to count)
  }
  return nullptr;
}

const link::Frame* BoardLink::poll(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (bool first = true;; first = false) {
    if (const link::Frame* f = take_buffered()) return f;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left <= 0ms && !first) return nullptr;  // (a zero timeout still reads what has arrived, once)
    at_ = 0;
    got_ = stream_->read(buffer_, sizeof buffer_, std::max(left, 0ms));
    counts_.bytes += got_;
    if (!got_ && left <= 0ms) return nullptr;
  }
}

const link::Frame& BoardLink::next_frame(std::chrono::milliseconds timeout, const char* waiting_for) {
  if (const link::Frame* f = poll(timeout)) return *f;
  if (reader_.other_version())
    throw Error(fmt::format("the board speaks link protocol version {}, this gnclab {}: rebuild the image "
                            "with this gnclab (gnclab firmware build)", reader_.other_version(),
                            link::protocol_version));
  if (log_.empty())
    throw LinkSilent(fmt::format("the board sent no {} within {:g} s over the {}", waiting_for,
                                 timeout.count() / 1000.0, stream_->describe()));
  throw LinkSilent(fmt::format("the board sent no {} within {:g} s; see {}", waiting_for, timeout.count() / 1000.0,
                               log_.string()));
}

LinkCounts BoardLink::counts() const {
  LinkCounts c = counts_;
  c.rejected = reader_.rejected();
  return c;
}

BoardIdentity BoardLink::identity(std::chrono::milliseconds timeout) {
  // One deadline for the whole identity: a board that keeps sending telemetry but lost one of
  // its list frames must not keep the caller waiting for ever.
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  BoardIdentity id;
  while (!link::decode(next_frame_until(deadline, "hello"), id.hello)) {
  }
  read_lists(id, deadline);
  return id;
}

const link::Frame& BoardLink::next_frame_until(std::chrono::steady_clock::time_point deadline, const char* waiting_for) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
  return next_frame(std::max(left, 1ms), waiting_for);
}

void BoardLink::read_lists(BoardIdentity& id, std::chrono::steady_clock::time_point deadline) {
  link::PluginInfo plugin;
  while (id.plugins.size() < id.hello.plugin_count)
    if (link::decode(next_frame_until(deadline, "plugin list"), plugin) && plugin.index == id.plugins.size())
      id.plugins.push_back(plugin);
  link::SignalInfo signal;
  while (id.signal_names.size() < id.hello.signal_count) {
    if (!link::decode(next_frame_until(deadline, "signal list"), signal) || signal.index != id.signal_names.size())
      continue;
    id.signal_names.emplace_back(signal.name);
    id.signal_units.emplace_back(signal.unit);
  }
  booted_ = true;
}

BoardIdentity BoardLink::boot(const BuiltImage& image, const fs::path& scenario_file, std::size_t plugin_count) {
  link::Hello hello;
  try {
    while (!link::decode(next_frame(board_boot_timeout, "hello"), hello)) {
    }
  } catch (const Error&) {
    if (!boot_error_.empty())
      throw Error(fmt::format("{}: the board did not boot: {}", scenario_file.string(), boot_error_));
    throw;
  }
  BoardIdentity id;
  id.hello = hello;
  if (hello.board != uint8_t(link_id(image.board)))
    throw Error(fmt::format("the image answers as board {} where {} was started; rebuild it", hello.board,
                            board_name(image.board)));
  if (hello.image_id != image.generated.image_id)
    throw Error(fmt::format("the board runs image {:08x} but {} generates {:08x}; rebuild it with gnclab "
                            "firmware build", hello.image_id, scenario_file.string(), image.generated.image_id));
  if (hello.plugin_count != plugin_count) throw Error("the board's plugins are not the scenario's; rebuild the image");
  read_lists(id, std::chrono::steady_clock::now() + board_boot_timeout);
  return id;
}

}  // namespace gnc::firmware
