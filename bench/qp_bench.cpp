// SPDX-License-Identifier: Apache-2.0
// duet_bench_qp — `law: qp` on the 17-DOF ASSIST robot, side by side in one run: Duet's dense QP solver and Ipopt
// on the very same QPs (one level of the whole-body task: 17 variables, 34 bound rows), the whole two-level law
// step (compose + CDTS + two QPs), and the planner core's whole step with `law: qp` beside the prioritized one.
//   duet_bench_qp [--benchmark_repetitions=3] [--calls N]
// After Google Benchmark's medians, each call timed alone (N calls of Duet's QP and of the planner step, N/50 of
// Ipopt's; default 20000): p50 / p99 / max, since a control cycle has to fit its slowest call, not its average.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <random>

#include "../libs/control/test/ipopt_qp.hpp"
#include "common/median_reporter.hpp"
#include "common/stats.hpp"
#include "common/planner_step.hpp"
#include "duet/ctrl/qp_law.hpp"
#include "duet/kin/whole_body.hpp"
#include "duet/plan/planner.hpp"
#include "duet/plan/setup.hpp"

namespace {

std::string source(const std::string& rel) {
  const char* s = std::getenv("DUET_SOURCE_DIR");
  return std::string(s ? s : DUET_SOURCE_DIR_FALLBACK) + "/" + rel;
}

constexpr int kProblems = 64;

// One level of the ASSIST task as a QP, as solve_qp builds it: the relative dual position (8 rows) with the
// joint bounds of a random configuration near its limits — so that some of the 34 rows bind.
struct LevelQp {
  Eigen::MatrixXd H, A_eq, A_in;
  Eigen::VectorXd f, b_eq, b_in;
};

struct Data {
  duet::kin::WholeBody assist = duet::kin::load_body(source("config/robots/assist_robot.yaml"));
  std::vector<duet::kin::BodyConfiguration> body;
  std::vector<duet::ctrl::StepLimits> limits;
  std::vector<LevelQp> qps;
  duet::ctrl::SolverOptions options;
  int active_rows{0};
  Data() {
    options.inverse.kind = duet::ctrl::InverseKind::kDampedLeastSquares;
    options.inverse.damping = 0.01;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    duet::kin::BodyKinematics k;
    duet::ctrl::QpLawWorkspace ws;
    for (int p = 0; p < kProblems; ++p) {
      duet::kin::BodyConfiguration c;
      c.base = duet::Vector3d(u(rng), u(rng), u(rng));
      c.torso = duet::VectorXq::Constant(1, 0.3 * u(rng));
      c.left = duet::VectorXq::NullaryExpr(7, [&] { return 1.2 * u(rng); });
      c.right = duet::VectorXq::NullaryExpr(7, [&] { return 1.2 * u(rng); });
      body.push_back(c);
      duet::ctrl::StepLimits lim;  // limits 0.05–0.5 rad away over a 0.5 s horizon, velocity 0.5 rad/s
      lim.q = duet::VectorXq::Zero(17);
      lim.lower = duet::VectorXq::NullaryExpr(17, [&] { return -(0.275 + 0.225 * u(rng)) / 0.5; });
      lim.upper = duet::VectorXq::NullaryExpr(17, [&] { return (0.275 + 0.225 * u(rng)) / 0.5; });
      lim.max_step = duet::VectorXq::Constant(17, 0.5);
      limits.push_back(lim);
      assist.evaluate(c, k);
      const duet::ctrl::Task t = duet::ctrl::make_task(duet::ctrl::PrimitiveKind::kDualPosition, k.x_r, k.J_r,
                                                       duet::dq::from_translation(duet::Vector3d(0, 0.4, 0)), 5.0);
      LevelQp q;
      const double l = options.inverse.damping;
      q.H = t.J.transpose() * t.J + l * l * Eigen::MatrixXd::Identity(17, 17);
      q.f = -(t.J.transpose() * t.input());
      Eigen::VectorXd lb(17), ub(17);
      for (int i = 0; i < 17; ++i) lb[i] = std::max(-0.5, lim.lower[i]), ub[i] = std::min(0.5, lim.upper[i]);
      q.A_in.resize(34, 17);
      q.A_in << Eigen::MatrixXd::Identity(17, 17), -Eigen::MatrixXd::Identity(17, 17);
      q.b_in.resize(34);
      q.b_in << ub, -lb;
      q.A_eq.resize(0, 17);
      q.b_eq.resize(0);
      qps.push_back(q);
      duet::ctrl::QpSolver s;
      s.resize(17, 0, 34);
      Eigen::VectorXd x(17);
      s.solve(q.H, q.f, q.A_eq, q.b_eq, q.A_in, q.b_in, x);
      for (int j = 0; j < 34; ++j) active_rows += s.was_active(j);
    }
  }
};

Data& data() {
  static Data d;
  return d;
}

void BM_Duet_QpLevel17(benchmark::State& s) {
  Data& d = data();
  duet::ctrl::QpSolver solver;
  solver.resize(17, 0, 34);
  Eigen::VectorXd x(17);
  int k = 0;
  for (auto _ : s) {
    const LevelQp& q = d.qps[static_cast<std::size_t>(k)];
    solver.forget_active_set();  // cold: each problem is another configuration
    benchmark::DoNotOptimize(solver.solve(q.H, q.f, q.A_eq, q.b_eq, q.A_in, q.b_in, x));
    k = (k + 1) % kProblems;
  }
}

void BM_Ipopt_QpLevel17(benchmark::State& s) {
  Data& d = data();
  int k = 0;
  for (auto _ : s) {
    const LevelQp& q = d.qps[static_cast<std::size_t>(k)];
    benchmark::DoNotOptimize(duet::ctrl::testing::solve_with_ipopt(q.H, q.f, q.A_eq, q.b_eq, q.A_in, q.b_in));
    k = (k + 1) % kProblems;
  }
}

// Compose + CDTS + the two-level law, prioritized and qp (68 bound rows over the two levels).
template <bool kQp>
void BM_Duet_WholeBodyStep17(benchmark::State& s) {
  Data& d = data();
  duet::kin::BodyKinematics kin;
  duet::ctrl::QpLawWorkspace ws;
  const duet::dq::DualQuaternion xr_d = duet::dq::from_translation(duet::Vector3d(0, 0.4, 0));
  const duet::dq::DualQuaternion xa_d = duet::dq::from_translation(duet::Vector3d(0.5, 0, 1.0));
  int k = 0;
  for (auto _ : s) {
    d.assist.evaluate(d.body[static_cast<std::size_t>(k)], kin);
    const duet::ctrl::Task levels[] = {
        duet::ctrl::make_task(duet::ctrl::PrimitiveKind::kDualPosition, kin.x_r, kin.J_r, xr_d, 5.0),
        duet::ctrl::make_task(duet::ctrl::PrimitiveKind::kDualPosition, kin.x_a, kin.J_a, xa_d, 5.0)};
    const auto& lim = d.limits[static_cast<std::size_t>(k)];
    const duet::ctrl::SolveResult r = kQp ? duet::ctrl::solve_qp(levels, d.options, lim, ws) : duet::ctrl::solve(levels, d.options, lim);
    benchmark::DoNotOptimize(r.dq.data());
    k = (k + 1) % kProblems;
  }
}

// The planner core's whole step (bench/common/planner_step.hpp), with each law.
void planner_step(benchmark::State& s, const std::string& planner_file) {
  duet::bench::planner_step(s, source(planner_file), source("config/components/assist/"));
}

BENCHMARK(BM_Duet_QpLevel17);
BENCHMARK(BM_Ipopt_QpLevel17);
BENCHMARK_TEMPLATE(BM_Duet_WholeBodyStep17, false)->Name("BM_Duet_WholeBodyStep17_prioritized");
BENCHMARK_TEMPLATE(BM_Duet_WholeBodyStep17, true)->Name("BM_Duet_WholeBodyStep17_qp");
BENCHMARK_CAPTURE(planner_step, prioritized, std::string("config/planner/assist_bench.yaml"))->Name("BM_Duet_PlannerStep17_prioritized");
BENCHMARK_CAPTURE(planner_step, qp, std::string("config/planner/assist_bench_qp.yaml"))->Name("BM_Duet_PlannerStep17_qp");

// Each call timed alone (steady_clock, ~20 ns a reading): the distribution the medians above do not show.
// `before(i)` runs untimed; a tenth as many calls (at most 1000) first, untimed: caches and a planner's first steps.
template <typename Before, typename Call>
duet::bench::Stats per_call_us(int calls, Before&& before, Call&& call) {
  std::vector<double> us(static_cast<std::size_t>(calls));
  for (int i = 0, warm_up = std::min(1000, calls / 10); i < warm_up; ++i) before(i), call(i);  // caches, first steps
  for (int i = 0; i < calls; ++i) {
    before(i);
    const auto t0 = std::chrono::steady_clock::now();
    call(i);
    us[static_cast<std::size_t>(i)] = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  }
  return duet::bench::stats(std::move(us));
}

void print_percentiles(int calls) {
  Data& d = data();
  duet::ctrl::QpSolver solver;
  solver.resize(17, 0, 34);
  Eigen::VectorXd x(17);
  const auto nothing = [](int) {};
  const auto duet_qp = per_call_us(calls, nothing, [&](int i) {
    const LevelQp& q = d.qps[static_cast<std::size_t>(i % kProblems)];
    solver.forget_active_set();
    benchmark::DoNotOptimize(solver.solve(q.H, q.f, q.A_eq, q.b_eq, q.A_in, q.b_in, x));
  });
  const auto ipopt_qp = per_call_us(std::max(1, calls / 50), nothing, [&](int i) {
    const LevelQp& q = d.qps[static_cast<std::size_t>(i % kProblems)];
    benchmark::DoNotOptimize(duet::ctrl::testing::solve_with_ipopt(q.H, q.f, q.A_eq, q.b_eq, q.A_in, q.b_in));
  });
  const auto step = [&](const char* file) {
    duet::bench::PlannerStepRig rig(source(file), source("config/components/assist/"));
    // A fresh planner every 5 s of planner time, as in the benchmark loop: untimed.
    return per_call_us(calls, [&](int) { if (rig.renew_due()) rig.renew(); }, [&](int) { rig.step(); });
  };
  const auto prioritized = step("config/planner/assist_bench.yaml");
  const auto qp = step("config/planner/assist_bench_qp.yaml");
  std::printf("\nper call (µs)                                   p50      p99      max    calls\n");
  const auto row = [](const char* what, const duet::bench::Stats& s) {
    std::printf("%-44s %7.2f  %7.2f  %7.1f  %7zu\n", what, s.p50, s.p99, s.max, s.n);
  };
  row("one level's QP, Duet (cold)", duet_qp);
  row("one level's QP, Ipopt", ipopt_qp);
  row("planner core step, prioritized", prioritized);
  row("planner core step, qp (warm-started)", qp);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  int calls = 20000;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--calls") == 0 && i + 1 < argc) {
      char* end = nullptr;
      const long v = std::strtol(argv[i + 1], &end, 10);
      if (*end != 0 || v < 1 || v > 10000000) {
        std::fprintf(stderr, "duet_bench_qp: --calls '%s': expected a count 1..10000000\n", argv[i + 1]);
        return 2;
      }
      calls = static_cast<int>(v);
      ++i;
    } else {
      std::fprintf(stderr, "duet_bench_qp: unknown argument '%s' (--calls N, or Google Benchmark's --benchmark_*)\n", argv[i]);
      return 2;
    }
  }
  duet::bench::MedianReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  const auto us = [&](const char* name) { return rep.time(name) / 1e3; };
  std::printf("\nlaw: qp on the 17-DOF ASSIST robot (µs per call)                   Duet     Ipopt   Ipopt/Duet  target\n");
  std::printf("one level's QP (17 variables, 34 bound rows, %.1f active on average)  %7.2f  %8.1f  %9.0fx    <= 20\n",
              static_cast<double>(data().active_rows) / kProblems, us("BM_Duet_QpLevel17"), us("BM_Ipopt_QpLevel17"),
              us("BM_Ipopt_QpLevel17") / us("BM_Duet_QpLevel17"));
  std::printf("compose + CDTS + two-level law: prioritized %.2f, qp %.2f\n", us("BM_Duet_WholeBodyStep17_prioritized"),
              us("BM_Duet_WholeBodyStep17_qp"));
  std::printf("planner core step (assist_bench): prioritized %.2f, qp %.2f                                      <= 40\n",
              us("BM_Duet_PlannerStep17_prioritized"), us("BM_Duet_PlannerStep17_qp"));
  print_percentiles(calls);
  return 0;
}
