// A linearly implicit (Rosenbrock-W) step for stiff systems: ROS34PW2 of Rang & Angermann, four
// stages, order 3 with an embedded order-2 solution, stiffly accurate and L-stable. It is a
// W-method: its order holds for any matrix in place of the Jacobian, so the Jacobian (forward
// differences of the right-hand side, n evaluations) is kept over many steps and the time
// derivative of a non-autonomous model is not needed (the W-matrix of the autonomised system).
//
// The stages are solved in the transformed variables u_i = sum_j Gamma_ij k_j (Hairer & Wanner,
// Solving ODEs II, sec. IV.7, eq. 7.25): (I / (h gamma) - J) u_i = f(t + alpha_i h, x + sum_j
// a_ij u_j) + sum_j (c_ij / h) u_j, with a = alpha Gamma^-1, c = diag(1/gamma) - Gamma^-1, the
// solution x + sum m_j u_j with m = b Gamma^-1. The coefficients are kept in the paper's form
// (alpha, Gamma, b, b^) and transformed once.
//
// References: J. Rang & L. Angermann, New Rosenbrock W-methods of order 3 for partial
// differential algebraic equations of index 1, BIT Numer. Math. 45 (2005) 761-787 (ROS34PW2);
// Hairer & Wanner, Solving ODEs II, 2nd ed., sec. IV.7 (Rosenbrock and W-methods).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace railhopf {

// A Rosenbrock-W method in the paper's form: stages, alpha_ij (j < i), Gamma_ij (j < i) and the
// diagonal gamma, weights b of the propagated and bh of the embedded solution.
struct WMethod {
  const char* name;
  int stages;
  double gamma;
  std::vector<std::vector<double>> alpha, Gamma;  // row i: entries j < i
  std::vector<double> b, bh;
  int error_order;  // order of the embedded solution: the step scales as err^(-1/(q+1))
};

inline const WMethod& ros34pw2() {
  static const WMethod m{"ros34pw2",
                         4,
                         0.435866521508459,
                         {{}, {0.87173304301691801}, {0.84457060015369423, -0.11299064236484185}, {0.0, 0.0, 1.0}},
                         {{},
                          {-0.87173304301691801},
                          {-0.90338057013044082, 0.054180672388095326},
                          {0.24212380706095346, -1.2232505839045147, 0.54526025533510214}},
                         {0.24212380706095346, -1.2232505839045147, 1.5452602553351020, 0.435866521508459},
                         {0.37810903145819369, -0.096042292212423178, 0.5, 0.2179332607542295},
                         2};
  return m;
}

// Steps of a W-method on an n-state system: the held Jacobian J, the LU factors of
// I / (h gamma) - J for the last step size, the transformed coefficients.
class WStepper {
 public:
  // Accepted steps after which the Jacobian is formed again (also after a rejected step taken
  // with an older one).
  static constexpr int kJacobianAge = 20;

  WStepper(const WMethod& m, int n) : m_(m), n_(n), J_(n, n), u_(m.stages, std::vector<double>(n)), X_(n), r_(n) {
    const int s = m.stages;
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(s, s), A = Eigen::MatrixXd::Zero(s, s);
    for (int i = 0; i < s; ++i) {
      G(i, i) = m.gamma;
      for (int j = 0; j < i; ++j) {
        G(i, j) = m.Gamma[i][j];
        A(i, j) = m.alpha[i][j];
      }
    }
    const Eigen::MatrixXd Gi = G.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(s, s));
    const Eigen::MatrixXd a = A * Gi;
    const Eigen::RowVectorXd b = Eigen::Map<const Eigen::RowVectorXd>(m.b.data(), s) * Gi;
    const Eigen::RowVectorXd bh = Eigen::Map<const Eigen::RowVectorXd>(m.bh.data(), s) * Gi;
    a_.assign(s, std::vector<double>(s, 0.0));
    c_.assign(s, std::vector<double>(s, 0.0));
    node_.assign(s, 0.0);
    mw_.assign(s, 0.0);
    ew_.assign(s, 0.0);
    for (int i = 0; i < s; ++i) {
      for (int j = 0; j < i; ++j) {
        a_[i][j] = a(i, j);
        c_[i][j] = -Gi(i, j);
        node_[i] += m.alpha[i][j];
      }
      mw_[i] = b(i);
      ew_[i] = b(i) - bh(i);
    }
  }

  const WMethod& method() const { return m_; }
  long jacobians() const { return jacobians_; }

  // J = df/dx at (t, x) by forward differences from f0 = f(t, x) (n evaluations by f).
  template <class F>
  void form_jacobian(F&& f, double t, const std::vector<double>& x, const std::vector<double>& f0) {
    std::vector<double>& xp = X_;
    xp = x;
    const double eps = std::sqrt(std::numeric_limits<double>::epsilon());
    for (int j = 0; j < n_; ++j) {
      const double d = eps * std::max(std::fabs(x[j]), 1e-3);
      xp[j] = x[j] + d;
      f(t, xp, r_);
      xp[j] = x[j];
      for (int i = 0; i < n_; ++i) J_(i, j) = (r_[i] - f0[i]) / d;
    }
    h_lu_ = 0.0;  // refactor
    age_ = 0;
    ++jacobians_;
    rho_ = -1.0;
  }

  // Spectral radius of the held Jacobian [1/s]: (|J^m v| / |v|)^(1/m) for m = 24 from v = (1, .., 1),
  // rescaled at each product (computed once per Jacobian).
  double spectral_radius() {
    if (rho_ >= 0.0) return rho_;
    constexpr int m = 24;
    Eigen::VectorXd v = Eigen::VectorXd::Ones(n_) / std::sqrt(static_cast<double>(n_));
    double log_growth = 0.0;
    for (int k = 0; k < m; ++k) {
      v = J_ * v;
      const double g = v.norm();
      if (!(g > 0.0) || !std::isfinite(g)) return rho_ = g > 0.0 ? g : 0.0;
      log_growth += std::log(g);
      v /= g;
    }
    return rho_ = std::exp(log_growth / m);
  }

  // Whether the next step forms the Jacobian first: none yet, too old, or a rejection with an old one.
  bool jacobian_due(bool rejected_last) const { return jacobians_ == 0 || age_ >= kJacobianAge || (rejected_last && age_ > 0); }
  void accepted() { ++age_; }
  // The held Jacobian is formed again before the next step (a switch back to this method).
  void expire() { age_ = kJacobianAge; }

  // One step of size h from (t, x), f0 = f(t, x): the solution xn and the error estimate err
  // (propagated minus embedded solution).
  template <class F>
  void step(F&& f, double t, const std::vector<double>& x, const std::vector<double>& f0, double h,
            std::vector<double>& xn, std::vector<double>& err) {
    if (h != h_lu_) {
      Eigen::MatrixXd W = -J_;
      W.diagonal().array() += 1.0 / (h * m_.gamma);
      lu_.compute(W);
      h_lu_ = h;
    }
    const int s = m_.stages;
    Eigen::Map<Eigen::VectorXd> r(r_.data(), n_);
    for (int i = 0; i < s; ++i) {
      if (i == 0) {
        r_ = f0;
      } else {
        for (int k = 0; k < n_; ++k) {
          double acc = x[k];
          for (int j = 0; j < i; ++j) acc += a_[i][j] * u_[j][k];
          X_[k] = acc;
        }
        f(t + node_[i] * h, X_, r_);
      }
      for (int j = 0; j < i; ++j)
        for (int k = 0; k < n_; ++k) r_[k] += c_[i][j] / h * u_[j][k];
      Eigen::Map<Eigen::VectorXd>(u_[i].data(), n_) = lu_.solve(r);
    }
    for (int k = 0; k < n_; ++k) {
      double xs = x[k], es = 0.0;
      for (int j = 0; j < s; ++j) {
        xs += mw_[j] * u_[j][k];
        es += ew_[j] * u_[j][k];
      }
      xn[k] = xs;
      err[k] = es;
    }
  }

 private:
  const WMethod& m_;
  int n_;
  Eigen::MatrixXd J_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  double h_lu_ = 0.0;
  int age_ = 0;
  long jacobians_ = 0;
  double rho_ = -1.0;
  std::vector<std::vector<double>> a_, c_, u_;
  std::vector<double> node_, mw_, ew_, X_, r_;
};

}  // namespace railhopf
