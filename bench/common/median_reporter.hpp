// SPDX-License-Identifier: Apache-2.0
#pragma once
// Google Benchmark's console output, and each benchmark's time kept by name for a summary table afterwards (with
// --benchmark_repetitions, the median under the plain name).
#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

namespace duet::bench {

class MedianReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> ns;  ///< real time per iteration, ns
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      std::string name = r.benchmark_name();
      const std::string suffix = "_median";
      if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
        name.resize(name.size() - suffix.size());
      else if (r.run_type == Run::RT_Aggregate)
        continue;
      ns[name] = r.GetAdjustedRealTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  /// The time of `name` (0 when it did not run).
  double time(const std::string& name) const {
    const auto it = ns.find(name);
    return it == ns.end() ? 0.0 : it->second;
  }
};

}  // namespace duet::bench
