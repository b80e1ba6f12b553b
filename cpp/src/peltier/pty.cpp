#include "fracpp/peltier/pty.hpp"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>

#include "fracpp/peltier/serial.hpp"

namespace fracpp {
namespace peltier {

namespace {
void make_raw(int fd, const std::string& name) {
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) throw SerialError(name, "tcgetattr", errno);
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) throw SerialError(name, "tcsetattr", errno);
}

void sleep_for(double seconds) {
  if (!(seconds > 0.0)) return;
  timespec ts{static_cast<time_t>(seconds), static_cast<long>((seconds - static_cast<time_t>(seconds)) * 1e9)};
  while (::nanosleep(&ts, &ts) != 0 && errno == EINTR) {
  }
}
}  // namespace

PseudoTerminal::PseudoTerminal() {
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master_ < 0) throw SerialError("/dev/ptmx", "posix_openpt", errno);
  try {
    if (::grantpt(master_) != 0) throw SerialError("/dev/ptmx", "grantpt", errno);
    if (::unlockpt(master_) != 0) throw SerialError("/dev/ptmx", "unlockpt", errno);
    char name[128];
    if (::ptsname_r(master_, name, sizeof name) != 0) throw SerialError("/dev/ptmx", "ptsname_r", errno);
    slave_path_ = name;
    const int flags = ::fcntl(master_, F_GETFL);
    if (flags < 0 || ::fcntl(master_, F_SETFL, flags | O_NONBLOCK) != 0) {
      throw SerialError(slave_path_, "fcntl(O_NONBLOCK) on the master", errno);
    }
    make_raw(master_, slave_path_ + " (master)");
    // Raw mode on the slave side too, before any host opens it: a cooked slave would echo and
    // translate the device's bytes. The pty keeps these settings across the host's opens and
    // closes; the slave is not held open here, so a host's TIOCEXCL ends with its last close.
    const int slave = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
    if (slave < 0) throw SerialError(slave_path_, "open (slave)", errno);
    try {
      make_raw(slave, slave_path_);
    } catch (...) {
      ::close(slave);
      throw;
    }
    ::close(slave);
  } catch (...) {
    close();
    throw;
  }
}

PseudoTerminal::~PseudoTerminal() { close(); }

void PseudoTerminal::close() noexcept {
  if (master_ >= 0) {
    ::close(master_);
    master_ = -1;
  }
}

std::size_t PseudoTerminal::read(uint8_t* buffer, std::size_t capacity) {
  if (master_ < 0 || capacity == 0) return 0;
  const ssize_t n = ::read(master_, buffer, capacity);
  // EIO: no slave open (host gone); EAGAIN: nothing to read.
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

std::size_t PseudoTerminal::write(const uint8_t* data, std::size_t n) {
  if (master_ < 0 || n == 0) return 0;
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(master_, data + done, n - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
    } else if (w < 0 && errno == EINTR) {
      continue;
    } else {
      break;
    }
  }
  return done;
}

bool PseudoTerminal::wait_readable(double timeout) {
  if (master_ < 0) {
    sleep_for(timeout);
    return false;
  }
  pollfd pfd{master_, POLLIN, 0};
  const double t = timeout > 0.0 ? timeout : 0.0;
  timespec ts{static_cast<time_t>(t), static_cast<long>((t - static_cast<time_t>(t)) * 1e9)};
  const int r = ::ppoll(&pfd, 1, &ts, nullptr);
  if (r <= 0) return false;
  if (pfd.revents & POLLHUP) {
    // No host has the slave open: reads fail with EIO and poll returns at once; do not spin.
    sleep_for(t);
    return false;
  }
  return (pfd.revents & POLLIN) != 0;
}

}  // namespace peltier
}  // namespace fracpp
