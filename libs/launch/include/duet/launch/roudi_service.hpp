// SPDX-License-Identifier: Apache-2.0
#pragma once
// iceoryx's RouDi as a service of `duet launch` on a host of a shared-memory deployment with Cyclone DDS
// components: started before them (unless one already runs on the host: iceoryx allows one per host, and a
// RouDi that is not ours is used, not supervised), up when its socket answers, its output prefixed like a
// component's, its end a failure of the deployment (the components' shared memory ends with it), stopped after
// every component (RouDi sends SIGTERM to the processes still registered with it when it stops).
#include <sys/types.h>

#include <ostream>
#include <string>

namespace duet::launch {

class RoudiService {
 public:
  RoudiService() = default;
  RoudiService(const RoudiService&) = delete;
  RoudiService& operator=(const RoudiService&) = delete;
  ~RoudiService();

  /// Starts `executable` (iox-roudi) unless a RouDi already answers; returns "" once one answers, else why not
  /// (it exited, or did not answer within `timeout_s`).
  std::string start(const std::string& executable, double timeout_s, std::ostream& out);
  /// "" while ours runs (or none is ours); else how it ended, once. Moves its output to `out`.
  std::string poll(std::ostream& out);
  /// Stops ours (SIGTERM, then SIGKILL after 5 s).
  void stop(std::ostream& out);
  bool ours() const { return pid_ > 0; }

 private:
  pid_t pid_{-1};
  int fd_{-1};
  std::string partial_;
};

}  // namespace duet::launch
