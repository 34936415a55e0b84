// SPDX-License-Identifier: Apache-2.0
// `duet record`, `duet replay`, `duet bag info|export|recover`.
#include <cerrno>
#include <cstring>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <ostream>

#include "duet/bag/bag_tools.hpp"
#include "duet/bag/player.hpp"
#include "duet/bag/recorder.hpp"
#include "dds_verb.hpp"
#include "duet/cli/commands.hpp"
#include "duet/error.hpp"

namespace duet::cli {
using namespace detail;

int record_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return guarded(err, "record", [&] {
    bag::RecordOptions o;
    o.dds = dds_defaults();
    o.dds.socket_buffer_bytes = 4u << 20;  // bursts of 100k+ samples/s; the kernel caps it at net.core.rmem_max
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (a == "-a" || a == "--all") {
        o.all = true;
        continue;
      }
      if (a.rfind("-", 0) != 0) {
        o.topics.push_back(a);
        continue;
      }
      DUET_THROW_UNLESS(ConfigError, i + 1 < args.size(), a, ": missing value");
      const std::string& v = args[++i];
      if (dds_flag(a, v, o.dds)) continue;
      if (a == "-o" || a == "--output") o.output = v;
      else if (a == "--regex") o.regex = v;
      else if (a == "--compression") o.writer.compression = bag::parse_compression(v);
      else if (a == "--chunk-size") {
        const double n = number(a, v);
        // Bounded so that Duet's own reader (kMaxChunkBytes) reads every chunk this writes.
        DUET_THROW_UNLESS(ConfigError, n >= 1024 && n <= static_cast<double>(bag::kMaxChunkBytes / 4), "--chunk-size ", v,
                          ", expected 1024..", bag::kMaxChunkBytes / 4, " bytes");
        o.writer.chunk_size = static_cast<std::size_t>(n);
      }
      else if (a == "--flush-period") o.flush_period_s = number(a, v);
      else if (a == "--split-size") o.split_bytes = static_cast<std::uint64_t>(number(a, v) * 1e6);
      else if (a == "--split-duration") o.split_duration_s = number(a, v);
      else if (a == "--duration") o.duration_s = number(a, v);
      else if (a == "--status-period") o.status_period_s = number(a, v);
      else if (a == "--socket-buffer") o.dds.socket_buffer_bytes = static_cast<std::size_t>(number(a, v) * 1e6);
      else throw ConfigError("unknown option '" + a + "'");
    }
    install_signals();
    const bag::RecordSummary s = bag::record(o, g_stop, err);
    char line[256];
    std::snprintf(line, sizeof line, "recorded %llu messages, %.2f MB in %.1f s, lost %llu, into", static_cast<unsigned long long>(s.messages),
                  static_cast<double>(s.bytes) / 1e6, s.seconds, static_cast<unsigned long long>(s.lost));
    out << line;
    for (const auto& f : s.files) out << ' ' << f;
    out << '\n';
    for (const auto& t : s.topics)
      out << "  " << t.topic << "  " << t.type << "  " << t.messages << " msgs  " << t.bytes << " B  lost " << t.lost << '\n';
    return 0;
  });
}

int replay_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return guarded(err, "replay", [&] {
    bag::ReplayOptions o;
    o.dds = dds_defaults();
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (a == "--loop") {
        o.loop = true;
        continue;
      }
      if (a == "--no-keys") {
        o.keys = false;
        continue;
      }
      if (a.rfind("-", 0) != 0) {
        DUET_THROW_UNLESS(ConfigError, o.file.empty(), "more than one FILE: '", o.file, "' and '", a, "'");
        o.file = a;
        continue;
      }
      DUET_THROW_UNLESS(ConfigError, i + 1 < args.size(), a, ": missing value");
      const std::string& v = args[++i];
      if (dds_flag(a, v, o.dds)) continue;
      if (a == "--rate") o.rate = number(a, v);
      else if (a == "--start-offset") o.start_offset_s = number(a, v);
      else if (a == "--topics") {
        for (std::size_t s = 0, e; s <= v.size(); s = e + 1) {
          e = v.find(',', s);
          if (e == std::string::npos) e = v.size();
          if (e > s) o.topics.push_back(v.substr(s, e - s));
        }
      } else if (a == "--remap") o.remap.insert(bag::parse_remap(v));
      else if (a == "--wait-for-readers") o.wait_for_readers_s = number(a, v);
      else throw ConfigError("unknown option '" + a + "'");
    }
    DUET_THROW_UNLESS(ConfigError, !o.file.empty(), "missing FILE.mcap");
    install_signals();
    const bag::ReplaySummary s = bag::replay(o, g_stop, err);
    char line[256];
    std::snprintf(line, sizeof line, "replayed %llu messages in %.2f s (%llu failed); timing error p50 %.1f us, p99 %.1f us, max %.1f us\n",
                  static_cast<unsigned long long>(s.published), s.seconds, static_cast<unsigned long long>(s.failed),
                  s.timing_error_p50_us, s.timing_error_p99_us, s.timing_error_max_us);
    out << line;
    return s.failed == 0 ? 0 : 1;
  });
}

int bag_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return guarded(err, "bag", [&] {
    DUET_THROW_UNLESS(ConfigError, args.size() >= 2, "expected info FILE | export FILE [--topics T,..] [-o OUT] | recover FILE [-o OUT]");
    const std::string& verb = args[0];
    const std::string& file = args[1];
    std::string output;
    std::vector<std::string> topics;
    bag::WriterOptions w;
    for (std::size_t i = 2; i < args.size(); ++i) {
      DUET_THROW_UNLESS(ConfigError, i + 1 < args.size(), args[i], ": missing value");
      const std::string& a = args[i];
      const std::string& v = args[++i];
      if (a == "-o" || a == "--output") output = v;
      else if (a == "--topics") topics.push_back(v);
      else if (a == "--compression") w.compression = bag::parse_compression(v);
      else throw ConfigError("unknown option '" + a + "'");
    }
    if (verb == "info") {
      bag::print_info(bag::bag_info(file), out);
      return 0;
    }
    if (verb == "export") {
      std::ofstream f;
      if (!output.empty()) {
        f.open(output);
        DUET_THROW_UNLESS(ConfigError, f.good(), output, ": cannot write");
      }
      const std::uint64_t n = bag::export_jsonl(file, topics, output.empty() ? out : f);
      // Every write and the final flush are checked: `-o /dev/full` or a full disk is an error, not "exported".
      if (!output.empty()) f.close();
      std::ostream& written = output.empty() ? out : f;
      if (output.empty()) out.flush();
      if (!written) throw bag::BagError((output.empty() ? std::string("stdout") : output) + ": write failed after " +
                                        std::to_string(n) + " messages: " + std::strerror(errno));
      err << "exported " << n << " messages\n";
      return 0;
    }
    if (verb == "recover") {
      if (output.empty()) {
        output = file;
        const auto dot = output.rfind(".mcap");
        output = (dot == std::string::npos ? output : output.substr(0, dot)) + ".recovered.mcap";
      }
      const bag::RecoverResult r = bag::recover(file, output, w);
      for (const std::string& d : r.input.damaged) out << "dropped damaged chunk " << d << '\n';
      out << "recovered " << r.messages << " messages in " << r.input.chunks << " chunks from " << file
          << (r.input.complete ? " (it was complete)" : " (read stopped " + r.input.stopped + ")") << " into " << output << '\n';
      return 0;
    }
    throw ConfigError("unknown bag verb '" + verb + "' (expected info, export, recover)");
  });
}

}  // namespace duet::cli
