#pragma once
/// \file
/// A pseudo-terminal pair for the emulator: posix_openpt / grantpt / unlockpt, both ends in raw
/// mode (cfmakeraw), the master non-blocking. The slave path (e.g. /dev/pts/3) is what a host
/// opens with SerialPort as if it were the board's /dev/ttyACM0.
#include <cstddef>
#include <cstdint>
#include <string>

namespace fracpp {
namespace peltier {

class PseudoTerminal {
 public:
  /// Opens the pair; throws SerialError (serial.hpp) on failure.
  PseudoTerminal();
  ~PseudoTerminal();
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  const std::string& slave_path() const { return slave_path_; }
  int master_fd() const { return master_; }

  /// Non-blocking read from the master: bytes the host wrote. 0 when none (or no host is
  /// connected: the slave is closed).
  std::size_t read(uint8_t* buffer, std::size_t capacity);
  /// Non-blocking write to the master: bytes for the host. Returns bytes accepted; bytes that
  /// do not fit (nobody reads the slave) are dropped, like a UART with no listener.
  std::size_t write(const uint8_t* data, std::size_t n);
  /// Waits up to `timeout` seconds for host bytes; false on timeout. While no host has the
  /// slave open (POLLHUP) it simply sleeps for the timeout.
  bool wait_readable(double timeout);
  void close() noexcept;

 private:
  int master_ = -1;
  std::string slave_path_;
};

}  // namespace peltier
}  // namespace fracpp
