// SPDX-License-Identifier: Apache-2.0
#pragma once
// A serial device opened raw (termios: no echo, no line editing, no translation) at a baud rate, 8N1 — a USB
// serial adapter or, in tests, a pseudo-terminal — and the pseudo-terminal pair an emulator offers as a device.
// open() reports failure with errno text instead of throwing: a device that is unplugged is a runtime fault of
// the driver (retried), not a configuration error.
#include <cstddef>
#include <cstdint>
#include <string>

namespace duet::dev {

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort() { close(); }
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  /// Opens `device` raw at `baud` (115200, 57600, 38400, 19200 or 9600), 8N1. False with error() on failure.
  bool open(const std::string& device, int baud);
  void close();
  bool is_open() const { return fd_ >= 0; }
  /// Bytes read (0 on timeout); -1 when the device is gone (EIO/ENXIO/hang-up: unplugged).
  long read(std::uint8_t* buf, std::size_t cap, int timeout_ms) noexcept;
  bool write(const std::uint8_t* buf, std::size_t n) noexcept;
  const std::string& error() const { return error_; }

 private:
  int fd_{-1};
  std::string error_;
};

/// The master side of a pseudo-terminal whose slave is set raw; `slave_path()` is the device a driver opens.
class PseudoTerminal {
 public:
  PseudoTerminal();  ///< throws duet::Error when no pty can be made
  ~PseudoTerminal();
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;
  const std::string& slave_path() const { return slave_; }
  int master_fd() const { return master_; }
  long read(std::uint8_t* buf, std::size_t cap, int timeout_ms) noexcept;
  bool write(const std::uint8_t* buf, std::size_t n) noexcept;

 private:
  int master_{-1}, slave_fd_{-1};
  std::string slave_;
};

}  // namespace duet::dev
