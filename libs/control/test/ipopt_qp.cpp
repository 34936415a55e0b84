// SPDX-License-Identifier: Apache-2.0
#include "ipopt_qp.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

namespace duet::ctrl::testing {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class QpNlp final : public Ipopt::TNLP {
 public:
  QpNlp(const Eigen::MatrixXd& H, const Eigen::VectorXd& f, const Eigen::MatrixXd& A_eq, const Eigen::VectorXd& b_eq,
        const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b_in)
      : H_(H), f_(f), b_eq_(b_eq), b_in_(b_in), A_(A_eq.rows() + A_in.rows(), H.rows()) {
    if (A_eq.rows() > 0) A_.topRows(A_eq.rows()) = A_eq;
    if (A_in.rows() > 0) A_.bottomRows(A_in.rows()) = A_in;
  }
  Eigen::VectorXd solution;
  double objective_value{0};

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = static_cast<Index>(H_.rows());
    m = static_cast<Index>(A_.rows());
    nnz_jac = n * m;
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) xl[i] = -2e19, xu[i] = 2e19;
    const Index me = static_cast<Index>(b_eq_.size());
    for (Index i = 0; i < m; ++i) {
      if (i < me) gl[i] = gu[i] = b_eq_(i);
      else gl[i] = -2e19, gu[i] = b_in_(i - me);
    }
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x0, bool, Number*, Number*, Index, bool, Number*) override {
    for (Index i = 0; i < n; ++i) x0[i] = 0;
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& obj) override {
    const Eigen::Map<const Eigen::VectorXd> v(x, n);
    obj = 0.5 * v.dot(H_ * v) + f_.dot(v);
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    Eigen::Map<Eigen::VectorXd>(g, n) = H_ * Eigen::Map<const Eigen::VectorXd>(x, n) + f_;
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    Eigen::Map<Eigen::VectorXd>(g, m) = A_ * Eigen::Map<const Eigen::VectorXd>(x, n);
    return true;
  }
  bool eval_jac_g(Index n, const Number*, bool, Index m, Index, Index* row, Index* col, Number* values) override {
    Index k = 0;
    for (Index i = 0; i < m; ++i)
      for (Index j = 0; j < n; ++j, ++k) {
        if (values) values[k] = A_(i, j);
        else row[k] = i, col[k] = j;
      }
    return true;
  }
  bool eval_h(Index n, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index, Index* row, Index* col,
              Number* values) override {
    Index k = 0;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j, ++k) {
        if (values) values[k] = obj_factor * H_(i, j);
        else row[k] = i, col[k] = j;
      }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* xs, const Number*, const Number*, Index, const Number*,
                         const Number*, Number obj, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution = Eigen::Map<const Eigen::VectorXd>(xs, n);
    objective_value = obj;
  }

 private:
  Eigen::MatrixXd H_;
  Eigen::VectorXd f_, b_eq_, b_in_;
  Eigen::MatrixXd A_;
};

const char* word(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    default: return "other";
  }
}

}  // namespace

IpoptAnswer solve_with_ipopt(const Eigen::MatrixXd& H, const Eigen::VectorXd& f, const Eigen::MatrixXd& A_eq,
                             const Eigen::VectorXd& b_eq, const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b_in) {
  Ipopt::SmartPtr<QpNlp> nlp = new QpNlp(H, f, A_eq, b_eq, A_in, b_in);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-12);
  app->Options()->SetNumericValue("bound_relax_factor", 0);  // the constraints as written, not relaxed by 1e-8
  app->Options()->SetStringValue("hessian_constant", "yes");
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("jac_d_constant", "yes");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetIntegerValue("max_iter", 3000);
  IpoptAnswer a;
  if (app->Initialize() != Ipopt::Solve_Succeeded) return a;
  const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  a.status = word(s);
  // Only a solve to `tol` is a reference: "acceptable level" stops at 1e-6 on the scaled error, which was seen 0.6 %
  // above the optimum on a QP with a dependent equality (the KKT conditions proved the other answer optimal).
  a.solved = s == Ipopt::Solve_Succeeded;
  a.infeasible = s == Ipopt::Infeasible_Problem_Detected || s == Ipopt::Restoration_Failed;
  a.x = nlp->solution;
  a.objective = nlp->objective_value;
  return a;
}

}  // namespace duet::ctrl::testing
