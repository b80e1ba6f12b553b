#include "fracpp/peltier/serial.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>

// The kernel's termios2 (arbitrary rates with BOTHER). glibc's <termios.h> does not declare it
// and <asm/termbits.h> clashes with <termios.h>, so the ABI struct is spelled out here; TCGETS2 /
// TCSETS2 from <sys/ioctl.h> refer to it by this name.
#if defined(__linux__)
struct termios2 {
  tcflag_t c_iflag, c_oflag, c_cflag, c_lflag;
  cc_t c_line;
  cc_t c_cc[19];
  speed_t c_ispeed, c_ospeed;
};
#ifndef BOTHER
#define BOTHER 0010000
#endif
#endif

namespace fracpp {
namespace peltier {

namespace {

std::string with_errno(const std::string& port, const std::string& what, int code) {
  return "serial port " + port + ": " + what + ": " + std::strerror(code);
}

struct StandardRate {
  int rate;
  speed_t constant;
};

const StandardRate kRates[] = {
    {9600, B9600},     {19200, B19200},   {38400, B38400},     {57600, B57600},
    {115200, B115200}, {230400, B230400}, {460800, B460800},   {500000, B500000},
    {576000, B576000}, {921600, B921600}, {1000000, B1000000}, {2000000, B2000000}};

// The standard constant nearest (relative) to `rate`, and whether it is exact.
StandardRate nearest_rate(int rate, bool* exact) {
  StandardRate best = kRates[0];
  double best_error = 1e300;
  for (const auto& r : kRates) {
    const double error = std::fabs(std::log(static_cast<double>(r.rate) / rate));
    if (error < best_error) best_error = error, best = r;
  }
  *exact = best.rate == rate;
  return best;
}

}  // namespace

SerialError::SerialError(const std::string& port, const std::string& what, int error_code)
    : PeltierError(with_errno(port, what, error_code)), error_code_(error_code) {}

SerialPort::SerialPort(const std::string& path, SerialOptions options)
    : path_(path), options_(options) {
  if (path.empty()) throw std::invalid_argument("port must not be empty");
  if (options.baud <= 0) {
    throw std::invalid_argument("baud must be > 0, got " + std::to_string(options.baud));
  }
  if (!(options.write_timeout > 0.0) || !std::isfinite(options.write_timeout)) {
    throw std::invalid_argument("write_timeout must be > 0");
  }
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    const int code = errno;
    if (code == EBUSY) throw PortBusyError(path_, "open (in use)", code);
    throw SerialError(path_, "open", code);
  }
  try {
    if (options_.exclusive) {
      // flock is advisory but honoured by every fracpp client (and by root, which TIOCEXCL
      // does not stop); TIOCEXCL keeps other programs from opening the tty at all.
      if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        const int code = errno;
        if (code == EWOULDBLOCK) throw PortBusyError(path_, "exclusive open refused (locked by another client)", code);
        fail("flock");
      }
      if (::ioctl(fd_, TIOCEXCL) != 0) fail("ioctl(TIOCEXCL)");
    }
    configure();
  } catch (...) {
    close();
    throw;
  }
}

SerialPort::~SerialPort() { close(); }

SerialPort::SerialPort(SerialPort&& other) noexcept
    : path_(std::move(other.path_)), options_(other.options_), fd_(std::exchange(other.fd_, -1)),
      baud_(other.baud_), baud_exact_(other.baud_exact_) {}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    close();
    path_ = std::move(other.path_);
    options_ = other.options_;
    fd_ = std::exchange(other.fd_, -1);
    baud_ = other.baud_;
    baud_exact_ = other.baud_exact_;
  }
  return *this;
}

void SerialPort::fail(const std::string& what) const { throw SerialError(path_, what, errno); }

void SerialPort::configure() {
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) fail("tcgetattr");
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS | PARENB);
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  bool exact = false;
  const StandardRate standard = nearest_rate(options_.baud, &exact);
  ::cfsetispeed(&tio, standard.constant);
  ::cfsetospeed(&tio, standard.constant);
  if (::tcsetattr(fd_, TCSANOW, &tio) != 0) fail("tcsetattr");
  baud_ = options_.baud;
  baud_exact_ = exact;
#if defined(__linux__)
  if (!exact) {
    // Non-standard rate: termios2 with BOTHER. Drivers that cannot (some USB bridges, and the
    // pty, which has no line) keep the nearest standard constant set above.
    termios2 tio2{};
    if (::ioctl(fd_, TCGETS2, &tio2) == 0) {
      tio2.c_cflag &= ~static_cast<tcflag_t>(CBAUD);
      tio2.c_cflag |= BOTHER;
      tio2.c_ispeed = static_cast<speed_t>(options_.baud);
      tio2.c_ospeed = static_cast<speed_t>(options_.baud);
      termios2 check{};
      if (::ioctl(fd_, TCSETS2, &tio2) == 0 && ::ioctl(fd_, TCGETS2, &check) == 0 &&
          check.c_ospeed == static_cast<speed_t>(options_.baud)) {
        baud_exact_ = true;
      }
    }
  }
#endif
  ::tcflush(fd_, TCIOFLUSH);
}

std::size_t SerialPort::read(uint8_t* buffer, std::size_t capacity, double timeout) {
  if (fd_ < 0) throw SerialError(path_, "read on a closed port", EBADF);
  if (capacity == 0) return 0;
  if (!(timeout >= 0.0)) timeout = 0.0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  for (;;) {
    const ssize_t n = ::read(fd_, buffer, capacity);
    if (n > 0) return static_cast<std::size_t>(n);
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) fail("read");
    // n == 0 on a tty means no data (VMIN = 0); wait for some.
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return 0;
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - now).count();
    timespec ts{static_cast<time_t>(left / 1000000000), static_cast<long>(left % 1000000000)};
    pollfd pfd{fd_, POLLIN, 0};
    const int r = ::ppoll(&pfd, 1, &ts, nullptr);
    if (r < 0 && errno != EINTR) fail("poll");
    if (r > 0 && (pfd.revents & (POLLERR | POLLNVAL))) throw SerialError(path_, "poll", EIO);
    if (r > 0 && (pfd.revents & POLLHUP) && !(pfd.revents & POLLIN)) {
      throw SerialError(path_, "device hung up", EIO);
    }
  }
}

void SerialPort::write_all(const uint8_t* data, std::size_t n) {
  if (fd_ < 0) throw SerialError(path_, "write on a closed port", EBADF);
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) fail("write");
    pollfd pfd{fd_, POLLOUT, 0};
    const int r = ::poll(&pfd, 1, static_cast<int>(options_.write_timeout * 1000.0));
    if (r < 0 && errno != EINTR) fail("poll");
    if (r == 0) throw TimeoutError("serial port " + path_ + ": write stalled (no room in the output buffer)");
  }
}

void SerialPort::flush_input() {
  if (fd_ >= 0 && ::tcflush(fd_, TCIFLUSH) != 0) fail("tcflush");
}

void SerialPort::drain() {
  if (fd_ >= 0 && ::tcdrain(fd_) != 0) fail("tcdrain");
}

void SerialPort::close() noexcept {
  if (fd_ >= 0) {
    ::ioctl(fd_, TIOCNXCL);
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
    fd_ = -1;
  }
}

}  // namespace peltier
}  // namespace fracpp
