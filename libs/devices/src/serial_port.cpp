// SPDX-License-Identifier: Apache-2.0
#include "duet/dev/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "duet/error.hpp"

namespace duet::dev {
namespace {
speed_t baud_constant(int baud) {
  switch (baud) {
    case 115200: return B115200;
    case 57600: return B57600;
    case 38400: return B38400;
    case 19200: return B19200;
    case 9600: return B9600;
  }
  return B0;
}
bool make_raw(int fd, speed_t speed) {
  termios t{};
  if (tcgetattr(fd, &t) != 0) return false;
  cfmakeraw(&t);  // 8 data bits, no parity, no echo, no canonical mode, no CR/LF translation
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);  // 1 stop bit, no hardware flow control
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  cfsetispeed(&t, speed);
  cfsetospeed(&t, speed);
  return tcsetattr(fd, TCSANOW, &t) == 0;
}
long read_fd(int fd, std::uint8_t* buf, std::size_t cap, int timeout_ms) noexcept {
  pollfd p{fd, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r == 0) return 0;
  if (r < 0) return errno == EINTR ? 0 : -1;
  if (!(p.revents & POLLIN) && (p.revents & (POLLHUP | POLLERR | POLLNVAL))) return -1;
  const ssize_t n = ::read(fd, buf, cap);
  if (n < 0) return (errno == EAGAIN || errno == EINTR) ? 0 : -1;
  if (n == 0) return -1;  // end of file: the other side is gone
  return static_cast<long>(n);
}
bool write_fd(int fd, const std::uint8_t* buf, std::size_t n) noexcept {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd, buf + done, n - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(w);
  }
  return true;
}
}  // namespace

bool SerialPort::open(const std::string& device, int baud) {
  close();
  const speed_t speed = baud_constant(baud);
  if (speed == B0) {
    error_ = "unsupported baud rate " + std::to_string(baud);
    return false;
  }
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    error_ = "cannot open " + device + ": " + std::strerror(errno);
    return false;
  }
  if (!make_raw(fd_, speed)) {
    error_ = "cannot set " + device + " to raw " + std::to_string(baud) + " 8N1: " + std::strerror(errno);
    close();
    return false;
  }
  tcflush(fd_, TCIOFLUSH);
  error_.clear();
  return true;
}

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

long SerialPort::read(std::uint8_t* buf, std::size_t cap, int timeout_ms) noexcept {
  return fd_ < 0 ? -1 : read_fd(fd_, buf, cap, timeout_ms);
}
bool SerialPort::write(const std::uint8_t* buf, std::size_t n) noexcept { return fd_ >= 0 && write_fd(fd_, buf, n); }

PseudoTerminal::PseudoTerminal() {
  master_ = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  DUET_THROW_UNLESS(Error, master_ >= 0, "posix_openpt: ", std::strerror(errno));
  DUET_THROW_UNLESS(Error, grantpt(master_) == 0 && unlockpt(master_) == 0, "grantpt/unlockpt: ", std::strerror(errno));
  const char* name = ptsname(master_);
  DUET_THROW_UNLESS(Error, name != nullptr, "ptsname: ", std::strerror(errno));
  slave_ = name;
  // Held open and raw from the start: no echo of what the device writes, and the master never sees a hang-up
  // while the driver reconnects.
  slave_fd_ = ::open(slave_.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  DUET_THROW_UNLESS(Error, slave_fd_ >= 0 && make_raw(slave_fd_, B115200), "cannot set up ", slave_, ": ", std::strerror(errno));
  fcntl(master_, F_SETFL, O_NONBLOCK);
}

PseudoTerminal::~PseudoTerminal() {
  if (slave_fd_ >= 0) ::close(slave_fd_);
  if (master_ >= 0) ::close(master_);
}

long PseudoTerminal::read(std::uint8_t* buf, std::size_t cap, int timeout_ms) noexcept {
  return read_fd(master_, buf, cap, timeout_ms);
}
bool PseudoTerminal::write(const std::uint8_t* buf, std::size_t n) noexcept { return write_fd(master_, buf, n); }

}  // namespace duet::dev
