#pragma once
/// \file
/// POSIX serial transport for the Peltier board (and its emulator's pseudo-terminal): termios raw
/// mode, exclusive open (TIOCEXCL and flock), any baud rate (termios2/BOTHER on Linux, the nearest
/// standard constant where the driver refuses it), reads with a timeout, complete writes.
/// Also the host-side error hierarchy shared with the protocol client (client.hpp).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace fracpp {
namespace peltier {

/// Base of every host-side Peltier error (transport, protocol, device).
class PeltierError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An operating-system error on the serial port; what() names the port and the call.
class SerialError : public PeltierError {
 public:
  SerialError(const std::string& port, const std::string& what, int error_code);
  int error_code() const { return error_code_; }

 private:
  int error_code_;
};

/// The port is already open elsewhere (exclusive open refused).
class PortBusyError : public SerialError {
 public:
  using SerialError::SerialError;
};

/// No (complete) answer within the time allowed.
class TimeoutError : public PeltierError {
 public:
  using PeltierError::PeltierError;
};

struct SerialOptions {
  /// Bits per second; 250000 is exact on a 16 MHz AVR (U2X, UBRR = 7).
  int baud = 250000;
  /// Refuse the port when another process holds it (TIOCEXCL plus an flock).
  bool exclusive = true;
  /// A write that cannot make progress for this long throws TimeoutError (s).
  double write_timeout = 1.0;
};

/// An open serial port in raw mode (8N1, no flow control, no echo, VMIN = VTIME = 0).
/// Not copyable; movable. Every failure throws SerialError / PortBusyError naming the port.
class SerialPort {
 public:
  /// Opens `path`. Throws std::invalid_argument for an empty path or baud <= 0.
  explicit SerialPort(const std::string& path, SerialOptions options = {});
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;

  /// Reads what is available, waiting at most `timeout` seconds (poll) for the first byte.
  /// Returns the number of bytes read: 0 on timeout.
  std::size_t read(uint8_t* buffer, std::size_t capacity, double timeout);
  /// Writes all n bytes (waits for room; TimeoutError after options.write_timeout without progress).
  void write_all(const uint8_t* data, std::size_t n);
  /// Discards unread input (tcflush TCIFLUSH).
  void flush_input();
  /// Waits until all output has been transmitted (tcdrain).
  void drain();
  void close() noexcept;
  bool is_open() const { return fd_ >= 0; }

  const std::string& path() const { return path_; }
  int fd() const { return fd_; }
  /// The rate requested, and whether it is set exactly (termios2/BOTHER or a standard constant)
  /// or was approximated by the nearest standard constant.
  int baud() const { return baud_; }
  bool baud_exact() const { return baud_exact_; }

 private:
  void configure();
  [[noreturn]] void fail(const std::string& what) const;

  std::string path_;
  SerialOptions options_;
  int fd_ = -1;
  int baud_ = 0;
  bool baud_exact_ = false;
};

}  // namespace peltier
}  // namespace fracpp
