// SPDX-License-Identifier: Apache-2.0
// duet_netem IF_A IF_B CONTROL_FILE — a userspace network emulator between two interfaces (this kernel has no netem
// qdisc and no NFQUEUE): every Ethernet frame arriving on one is sent out of the other, after a delay (+ uniform
// jitter, so packets overtake each other: reordering), or dropped (loss), or sent twice (duplication). The frames
// are the real ones of the DDS processes on both sides; nothing is parsed but the Ethernet header's direction.
// Settings come from CONTROL_FILE, re-read when it changes: "delay_ms=50 jitter_ms=20 loss=0.2 dup=0.1 seed=1".
// Prints "netem ready" and "netem applied <settings>" (stdout, line-buffered) so a test awaits each change;
// on SIGTERM prints "netem frames=N dropped=D duplicated=U reordered=R".
#include <arpa/inet.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <queue>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::atomic<bool> g_stop{false};

struct Settings {
  double delay_ms{0}, jitter_ms{0}, loss{0}, dup{0};
  unsigned seed{1};
};

bool parse(const std::string& text, Settings& s, std::string& why) {
  Settings n;
  std::istringstream in(text);
  std::string item;
  while (in >> item) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) return why = "'" + item + "': expected KEY=VALUE", false;
    const std::string k = item.substr(0, eq);
    char* end = nullptr;
    const double v = std::strtod(item.c_str() + eq + 1, &end);
    if (*end != '\0' || !(v >= 0) || v > 1e6) return why = "'" + item + "': expected a number >= 0", false;
    if (k == "delay_ms") n.delay_ms = v;
    else if (k == "jitter_ms") n.jitter_ms = v;
    else if (k == "loss" && v <= 1) n.loss = v;
    else if (k == "dup" && v <= 1) n.dup = v;
    else if (k == "seed") n.seed = static_cast<unsigned>(v);
    else return why = "'" + item + "': unknown key or out of range", false;
  }
  if (n.jitter_ms > n.delay_ms) return why = "jitter_ms > delay_ms", false;
  s = n;
  return true;
}

int open_on(const char* ifname) {
  const int fd = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
  if (fd < 0) return -1;
  sockaddr_ll a{};
  a.sll_family = AF_PACKET;
  a.sll_protocol = htons(ETH_P_ALL);
  a.sll_ifindex = static_cast<int>(if_nametoindex(ifname));
  if (a.sll_ifindex == 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return ::close(fd), -1;
  int one = 1;
  ::setsockopt(fd, SOL_PACKET, PACKET_IGNORE_OUTGOING, &one, sizeof one);  // not what we send ourselves
  int buf = 8 << 20;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &buf, sizeof buf);
  return fd;
}

struct Held {
  std::int64_t release_ns;
  std::uint64_t order;  // arrival order
  int out_fd;
  std::vector<unsigned char> frame;
  bool operator>(const Held& o) const { return release_ns > o.release_ns || (release_ns == o.release_ns && order > o.order); }
};

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: duet_netem IF_A IF_B CONTROL_FILE\n";
    return 2;
  }
  std::signal(SIGTERM, [](int) { g_stop = true; });
  std::signal(SIGINT, [](int) { g_stop = true; });
  const int fa = open_on(argv[1]), fb = open_on(argv[2]);
  if (fa < 0 || fb < 0) {
    std::cerr << "duet_netem: cannot open " << (fa < 0 ? argv[1] : argv[2]) << ": " << std::strerror(errno) << '\n';
    return 1;
  }
  std::cout.setf(std::ios::unitbuf);
  Settings s;
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::priority_queue<Held, std::vector<Held>, std::greater<>> held;
  std::uint64_t frames = 0, dropped = 0, duplicated = 0, reordered = 0, order = 0, last_sent_order = 0;
  timespec mtime{};
  std::cout << "netem ready" << std::endl;
  std::vector<unsigned char> buf(65536);
  while (!g_stop) {
    struct stat st{};
    if (::stat(argv[3], &st) == 0 && (st.st_mtim.tv_sec != mtime.tv_sec || st.st_mtim.tv_nsec != mtime.tv_nsec)) {
      mtime = st.st_mtim;
      std::ifstream f(argv[3]);
      std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
      std::string why;
      if (parse(text, s, why)) {
        rng.seed(s.seed);
        std::cout << "netem applied delay_ms=" << s.delay_ms << " jitter_ms=" << s.jitter_ms << " loss=" << s.loss << " dup=" << s.dup
                  << std::endl;
      } else {
        std::cout << "netem refused " << argv[3] << ": " << why << std::endl;
      }
    }
    // Sleep until a frame arrives, the next held frame is due, or 5 ms pass (to look at the control file).
    int timeout_ms = 5;
    if (!held.empty()) timeout_ms = static_cast<int>(std::max<std::int64_t>(0, (held.top().release_ns - now_ns()) / 1000000));
    pollfd p[2] = {{fa, POLLIN, 0}, {fb, POLLIN, 0}};
    ::poll(p, 2, std::min(timeout_ms, 5));
    for (int i = 0; i < 2; ++i) {
      if (!(p[i].revents & POLLIN)) continue;
      for (;;) {
        const ssize_t n = ::recv(p[i].fd, buf.data(), buf.size(), MSG_DONTWAIT);
        if (n <= 0) break;
        ++frames;
        if (u(rng) < s.loss) {
          ++dropped;
          continue;
        }
        const int copies = u(rng) < s.dup ? 2 : 1;
        duplicated += static_cast<std::uint64_t>(copies - 1);
        for (int c = 0; c < copies; ++c) {
          const double d = s.delay_ms + (s.jitter_ms > 0 ? (2 * u(rng) - 1) * s.jitter_ms : 0);
          held.push({now_ns() + static_cast<std::int64_t>(d * 1e6), ++order, i == 0 ? fb : fa,
                     std::vector<unsigned char>(buf.begin(), buf.begin() + n)});
        }
      }
    }
    const std::int64_t t = now_ns();
    while (!held.empty() && held.top().release_ns <= t) {
      const Held& h = held.top();
      if (h.order < last_sent_order) ++reordered;
      last_sent_order = std::max(last_sent_order, h.order);
      ::send(h.out_fd, h.frame.data(), h.frame.size(), 0);
      held.pop();
    }
  }
  std::cout << "netem frames=" << frames << " dropped=" << dropped << " duplicated=" << duplicated << " reordered=" << reordered
            << std::endl;
  return 0;
}
