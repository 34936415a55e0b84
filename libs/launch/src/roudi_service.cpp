// SPDX-License-Identifier: Apache-2.0
#include "duet/launch/roudi_service.hpp"

#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <thread>

#include "child_process.hpp"
#include "duet/launch/deployment.hpp"
#include "duet/mw/shared_memory.hpp"

namespace duet::launch {
RoudiService::~RoudiService() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
}

std::string RoudiService::start(const std::string& executable, double timeout_s, std::ostream& out) {
  if (mw::roudi_running()) {
    out << "[launch] " << kRoudiService << ": a RouDi already runs on this host (" << mw::kRoudiSocket
        << " answers); using it, not supervising it\n" << std::flush;
    return "";
  }
  // Monitoring on (RouDi's default): a component that dies without saying so has its shared-memory ports released.
  pid_ = detail::spawn_child({executable, "--log-level", "warning"}, {}, fd_);
  out << "[launch] started " << kRoudiService << " (iceoryx, for this host's Cyclone DDS shared memory) pid " << pid_ << '\n'
      << std::flush;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!mw::roudi_running()) {
    detail::pump_lines(fd_, partial_, kRoudiService, out);
    int st = 0;
    if (waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      detail::pump_lines(fd_, partial_, kRoudiService, out);
      return std::string(kRoudiService) + " " + detail::how_it_ended(st) + " before it answered at " + mw::kRoudiSocket;
    }
    if (std::chrono::steady_clock::now() > deadline)
      return std::string(kRoudiService) + " did not answer at " + mw::kRoudiSocket + " within " + std::to_string(timeout_s) + " s";
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  out << "[launch] " << kRoudiService << " is up\n" << std::flush;
  return "";
}

std::string RoudiService::poll(std::ostream& out) {
  if (pid_ <= 0) return "";
  detail::pump_lines(fd_, partial_, kRoudiService, out);
  int st = 0;
  if (waitpid(pid_, &st, WNOHANG) != pid_) return "";
  pid_ = -1;
  detail::pump_lines(fd_, partial_, kRoudiService, out);
  return std::string(kRoudiService) + " " + detail::how_it_ended(st) + ": this host's Cyclone DDS components lost their shared memory";
}

void RoudiService::stop(std::ostream& out) {
  if (pid_ <= 0) return;
  kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  int st = 0;
  while (waitpid(pid_, &st, WNOHANG) == 0) {
    detail::pump_lines(fd_, partial_, kRoudiService, out);
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &st, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  detail::pump_lines(fd_, partial_, kRoudiService, out);
  pid_ = -1;
  out << "[launch] stopped " << kRoudiService << '\n' << std::flush;
}

}  // namespace duet::launch
