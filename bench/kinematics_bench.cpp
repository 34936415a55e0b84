// SPDX-License-Identifier: Apache-2.0
// Kinematics benchmarks, Duet beside KDL in one run (issue #2):
//   fkm; fkm + pose Jacobian; 14-DOF two-arm relative + absolute poses and Jacobians; one 17-DOF ASSIST
//   whole-body step (compose + two-level prioritized DLS).
// Every benchmark cycles through the same 1024 random configurations. A summary with ratios follows the
// Google Benchmark table (disable with --no-summary).
#include "common/median_reporter.hpp"
#include "common/planner_step.hpp"
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <map>
#include <numbers>
#include <random>

#include "duet/ctrl/task_solver.hpp"
#include "duet/kin/cdts.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/kin/whole_body.hpp"

namespace {

std::string source(const std::string& rel) {
  const char* s = std::getenv("DUET_SOURCE_DIR");
  return std::string(s ? s : DUET_SOURCE_DIR_FALLBACK) + "/" + rel;
}

constexpr int kConfigs = 1024;

struct Data {
  duet::kin::SerialChain lwr4 = duet::kin::load_robot(source("config/robots/kuka_lwr4.yaml"));
  duet::kin::WholeBody assist = duet::kin::load_body(source("config/robots/assist_robot.yaml"));
  KDL::Chain kdl;
  std::vector<duet::VectorXq> q7, q14;
  std::vector<KDL::JntArray> kq7;
  std::vector<duet::kin::BodyConfiguration> body;
  Data() {
    const double d[] = {0.31, 0, 0.4, 0, 0.39, 0, 0};
    const double pi = std::numbers::pi;
    const double alpha[] = {pi / 2, -pi / 2, -pi / 2, pi / 2, pi / 2, -pi / 2, 0};
    for (int i = 0; i < 7; ++i)
      kdl.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(0.0, alpha[i], d[i], 0.0)));
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(-2.5, 2.5);
    for (int k = 0; k < kConfigs; ++k) {
      duet::VectorXq a(7), b(14);
      for (int i = 0; i < 7; ++i) a[i] = u(rng);
      for (int i = 0; i < 14; ++i) b[i] = u(rng);
      q7.push_back(a);
      q14.push_back(b);
      KDL::JntArray j(7);
      j.data = Eigen::VectorXd(a);
      kq7.push_back(j);
      duet::kin::BodyConfiguration c;
      c.base = duet::Vector3d(u(rng), u(rng), u(rng));
      c.torso = duet::VectorXq::Constant(1, 0.3 * u(rng));
      c.left = b.head(7) * 0.5;
      c.right = b.tail(7) * 0.5;
      body.push_back(c);
    }
  }
};

Data& data() {
  static Data d;
  return d;
}

void BM_Duet_Fkm(benchmark::State& s) {
  Data& d = data();
  int k = 0;
  for (auto _ : s) {
    benchmark::DoNotOptimize(d.lwr4.fkm(d.q7[k]));
    k = (k + 1) & (kConfigs - 1);
  }
}
void BM_KDL_Fkm(benchmark::State& s) {
  Data& d = data();
  KDL::ChainFkSolverPos_recursive fk(d.kdl);
  KDL::Frame f;
  int k = 0;
  for (auto _ : s) {
    fk.JntToCart(d.kq7[k], f);
    benchmark::DoNotOptimize(f);
    k = (k + 1) & (kConfigs - 1);
  }
}
void BM_Duet_FkmJacobian(benchmark::State& s) {
  Data& d = data();
  duet::dq::DualQuaternion x;
  duet::Jacobian8 J;
  int k = 0;
  for (auto _ : s) {
    d.lwr4.fkm_and_jacobian(d.q7[k], x, J);
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(J.data());
    k = (k + 1) & (kConfigs - 1);
  }
}
void BM_KDL_FkJacobian(benchmark::State& s) {
  Data& d = data();
  KDL::ChainFkSolverPos_recursive fk(d.kdl);
  KDL::ChainJntToJacSolver jac(d.kdl);
  KDL::Frame f;
  KDL::Jacobian J(7);
  int k = 0;
  for (auto _ : s) {
    fk.JntToCart(d.kq7[k], f);
    jac.JntToJac(d.kq7[k], J);
    benchmark::DoNotOptimize(f);
    benchmark::DoNotOptimize(J.data.data());
    k = (k + 1) & (kConfigs - 1);
  }
}
void BM_Duet_TwoArmCdts14(benchmark::State& s) {
  Data& d = data();
  duet::dq::DualQuaternion x1, x2;
  duet::Jacobian8 Ja, Jb;
  duet::kin::CdtsState c;
  int k = 0;
  for (auto _ : s) {
    const duet::VectorXq& q = d.q14[k];
    d.lwr4.fkm_and_jacobian(q.head(7), x1, Ja);
    d.lwr4.fkm_and_jacobian(q.tail(7), x2, Jb);
    duet::kin::two_arm_task_space(x1, Ja, x2, Jb, c);
    benchmark::DoNotOptimize(c.x_r);
    benchmark::DoNotOptimize(c.x_a);
    benchmark::DoNotOptimize(c.J_r.data());
    benchmark::DoNotOptimize(c.J_a.data());
    k = (k + 1) & (kConfigs - 1);
  }
}
void BM_KDL_TwoArmFkJacobian14(benchmark::State& s) {
  // KDL has no cooperative task space: its peer is the two FK + Jacobian calls the CDTS starts from.
  Data& d = data();
  KDL::ChainFkSolverPos_recursive fk(d.kdl);
  KDL::ChainJntToJacSolver jac(d.kdl);
  KDL::Frame f1, f2;
  KDL::Jacobian J1(7), J2(7);
  int k = 0;
  for (auto _ : s) {
    fk.JntToCart(d.kq7[k], f1);
    jac.JntToJac(d.kq7[k], J1);
    const int k2 = (k + 511) & (kConfigs - 1);
    fk.JntToCart(d.kq7[k2], f2);
    jac.JntToJac(d.kq7[k2], J2);
    benchmark::DoNotOptimize(f1);
    benchmark::DoNotOptimize(f2);
    benchmark::DoNotOptimize(J1.data.data());
    benchmark::DoNotOptimize(J2.data.data());
    k = (k + 1) & (kConfigs - 1);
  }
}

void BM_Duet_WholeBodyStep17(benchmark::State& s) {
  // Compose the 17-DOF ASSIST body (corollary 4.1), then one two-level prioritized DLS step: relative dual
  // position first, absolute dual position second.
  Data& d = data();
  duet::kin::BodyKinematics kin;
  duet::ctrl::SolverOptions o;
  o.inverse.kind = duet::ctrl::InverseKind::kDampedLeastSquares;
  o.inverse.damping = 0.01;
  const duet::dq::DualQuaternion xr_d = duet::dq::from_translation(duet::Vector3d(0, 0.4, 0));
  const duet::dq::DualQuaternion xa_d = duet::dq::from_translation(duet::Vector3d(0.5, 0, 1.0));
  int k = 0;
  for (auto _ : s) {
    d.assist.evaluate(d.body[k], kin);
    const duet::ctrl::Task levels[] = {
        duet::ctrl::make_task(duet::ctrl::PrimitiveKind::kDualPosition, kin.x_r, kin.J_r, xr_d, 0.5),
        duet::ctrl::make_task(duet::ctrl::PrimitiveKind::kDualPosition, kin.x_a, kin.J_a, xa_d, 0.5)};
    const duet::ctrl::SolveResult r = duet::ctrl::solve(levels, o);
    benchmark::DoNotOptimize(r.dq.data());
    k = (k + 1) & (kConfigs - 1);
  }
}

BENCHMARK(BM_Duet_Fkm);
BENCHMARK(BM_KDL_Fkm);
BENCHMARK(BM_Duet_FkmJacobian);
BENCHMARK(BM_KDL_FkJacobian);
BENCHMARK(BM_Duet_TwoArmCdts14);
BENCHMARK(BM_KDL_TwoArmFkJacobian14);
BENCHMARK(BM_Duet_WholeBodyStep17);
// The planner core's whole step on the same 17-DOF ASSIST robot (bench/common/planner_step.hpp), assist_bench task.
void BM_Duet_PlannerStep17(benchmark::State& s) {
  duet::bench::planner_step(s, source("config/planner/assist_bench.yaml"), source("config/components/assist/"));
}
BENCHMARK(BM_Duet_PlannerStep17);

}  // namespace

int main(int argc, char** argv) {
  bool summary = true;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no-summary") == 0) summary = false;
    else args.push_back(argv[i]);
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  duet::bench::MedianReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  if (!summary) return 0;
  const auto t = [&](const char* name) { return rep.time(name); };
  std::printf("\nSummary (ns per call, same LWR 4 and configurations)        Duet       KDL   KDL/Duet  target\n");
  std::printf("fkm                                                      %8.1f  %8.1f  %8.2fx\n", t("BM_Duet_Fkm"),
              t("BM_KDL_Fkm"), t("BM_KDL_Fkm") / t("BM_Duet_Fkm"));
  std::printf("fkm + pose Jacobian                                      %8.1f  %8.1f  %8.2fx  >= 4x\n",
              t("BM_Duet_FkmJacobian"), t("BM_KDL_FkJacobian"), t("BM_KDL_FkJacobian") / t("BM_Duet_FkmJacobian"));
  std::printf("14-DOF two arms: x_r, x_a and Jacobians (KDL: 2x FK+Jac)  %8.1f  %8.1f  %8.2fx  <= 1500 ns\n",
              t("BM_Duet_TwoArmCdts14"), t("BM_KDL_TwoArmFkJacobian14"),
              t("BM_KDL_TwoArmFkJacobian14") / t("BM_Duet_TwoArmCdts14"));
  std::printf("17-DOF ASSIST whole-body step (compose + 2-level DLS)     %8.1f       n/a        n/a  <= 10000 ns\n",
              t("BM_Duet_WholeBodyStep17"));
  std::printf("17-DOF planner core step (plan::Planner::step, assist_bench) %8.1f       n/a        n/a  <= 10000 ns\n",
              t("BM_Duet_PlannerStep17"));
  return 0;
}
