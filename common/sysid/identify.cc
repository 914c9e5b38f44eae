#include "common/sysid/identify.h"

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/models/integrate.h"
#include "common/rhc/controller.h"

namespace drhc {
namespace {

// Columns whose largest magnitude is below this carry no information: the
// input columns (V) in a data set that never drives that input (the radio's
// D/A puts half an LSB, 2.4 mV, on a zero), and state columns (m/s, rad/s)
// that stay at rest.
constexpr double kMinInputV = 0.05;
constexpr double kMinState = 1e-3;
// An input that moves more than this between neighbouring frames is a step:
// derivative stencils across it are dropped (V).
constexpr double kStepV = 0.02;

// Central difference of f at every interior sample with evenly spaced
// neighbours (a dropped frame leaves a gap: no derivative there).
std::vector<std::optional<double>> CentralDifference(const IdDataSet& s,
                                                     const std::vector<double>& f) {
  std::vector<std::optional<double>> d(s.size());
  for (std::size_t k = 1; k + 1 < s.size(); ++k) {
    const double h1 = s[k].t_s - s[k - 1].t_s, h2 = s[k + 1].t_s - s[k].t_s;
    if (h1 <= 0 || std::abs(h1 - h2) > 1e-4) continue;
    d[k] = (f[k + 1] - f[k - 1]) / (h1 + h2);
  }
  return d;
}

// Whether the input is steady over frames k−2..k+2 (the stencil of a
// derivative of a finite-difference velocity).
bool InputSteady(const IdDataSet& s, std::size_t k) {
  if (k < 2 || k + 2 >= s.size()) return false;
  for (std::size_t j = k - 2; j < k + 2; ++j) {
    if ((s[j + 1].u - s[j].u).cwiseAbs().maxCoeff() > kStepV) return false;
  }
  return true;
}

// Rows of one linear equation over all data sets: regressors and target.
struct Equation {
  std::vector<std::string> names;
  std::vector<Eigen::VectorXd> rows;
  std::vector<double> targets;
  std::vector<bool> input_column;  // for the identifiability threshold
};

// Solves an equation with the identifiable columns only and adds its
// estimates to out.
void Solve(const Equation& eq, ParamSet* out) {
  const int n = static_cast<int>(eq.rows.size());
  const int p = static_cast<int>(eq.names.size());
  if (n == 0) return;
  std::vector<int> keep;
  for (int j = 0; j < p; ++j) {
    double m = 0.0;
    for (const Eigen::VectorXd& r : eq.rows) m = std::max(m, std::abs(r[j]));
    if (m >= (eq.input_column[j] ? kMinInputV : kMinState)) keep.push_back(j);
  }
  if (keep.empty() || n <= static_cast<int>(keep.size())) return;
  Eigen::MatrixXd A(n, static_cast<int>(keep.size()));
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < keep.size(); ++j) A(i, static_cast<int>(j)) = eq.rows[i][keep[j]];
    b[i] = eq.targets[i];
  }
  const LsFit fit = SolveLeastSquares(A, b);
  for (std::size_t j = 0; j < keep.size(); ++j) {
    (*out)[eq.names[keep[j]]] = {fit.theta[static_cast<int>(j)],
                                 fit.std_error[static_cast<int>(j)]};
  }
}

}  // namespace

LsFit SolveLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  LsFit fit;
  fit.rows = static_cast<int>(A.rows());
  // QR with column pivoting: the normal equations would square the
  // condition number.
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  fit.theta = qr.solve(b);
  const Eigen::VectorXd r = A * fit.theta - b;
  const double dof = std::max<double>(1.0, static_cast<double>(A.rows() - A.cols()));
  const double sigma2 = r.squaredNorm() / dof;
  const Eigen::MatrixXd cov = sigma2 * (A.transpose() * A).inverse();
  fit.std_error = cov.diagonal().cwiseMax(0.0).cwiseSqrt();
  fit.residual_rms = std::sqrt(r.squaredNorm() / std::max<double>(1.0, A.rows()));
  return fit;
}

namespace {

// One regressor column: a per-frame signal times a sign, or input i (whose
// integral is exact from the radio's frames).
struct Regressor {
  std::vector<double> values;
  double sign = 1.0;
  int input = -1;  // ≥ 0: the column is sign × U_input
};

// One equation ẏ − c = Σ θ_j regressor_j for one data set, turned into rows.
struct Signals {
  std::vector<double> y, c;  // target state signal and coupling (c empty: none)
  std::vector<Regressor> regressors;
  // The equation uses a data set only if it drives one of these inputs:
  // otherwise its states hold only camera noise (the surge equation in a
  // tail-fan test), and fitting that noise gives nonsense.
  std::vector<int> exciting_inputs;
};

// Whether frames a..b are evenly spaced (no dropped frame in the window).
bool Even(const IdDataSet& s, std::size_t a, std::size_t b) {
  const double h = s[a + 1].t_s - s[a].t_s;
  for (std::size_t k = a; k < b; ++k) {
    if (std::abs(s[k + 1].t_s - s[k].t_s - h) > 1e-4) return false;
  }
  return h > 0;
}

// The thesis's rows: one per frame, ẏ by central differences of the
// camera's (finite-difference) signal.
void AddDerivativeRows(const IdDataSet& s, const Signals& g, Equation* eq) {
  bool excited = false;
  for (const int i : g.exciting_inputs) {
    for (const IdSample& x : s) excited = excited || std::abs(x.u[i]) >= kMinInputV;
  }
  if (!excited) return;
  const auto dy = CentralDifference(s, g.y);
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (!dy[k] || !InputSteady(s, k)) continue;
    Eigen::VectorXd row(g.regressors.size());
    for (std::size_t j = 0; j < g.regressors.size(); ++j) {
      const Regressor& r = g.regressors[j];
      row[j] = r.sign * (r.input >= 0 ? s[k].u[r.input] : r.values[k]);
    }
    eq->rows.push_back(row);
    eq->targets.push_back(*dy[k] - (g.c.empty() ? 0.0 : g.c[k]));
  }
}

// The heading unwrapped along the frames (the camera wraps it to (−π, π]).
std::vector<double> Unwrapped(const IdDataSet& s) {
  std::vector<double> out(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    out[k] =
        k == 0 ? s[0].theta : out[k - 1] + std::remainder(s[k].theta - s[k - 1].theta, 2 * M_PI);
  }
  return out;
}

// Least squares A θ = b whose target noise is G n with n white (one entry
// per camera frame): the estimate of SolveLeastSquares, with the standard
// errors of its covariance σ² (AᵀA)⁻¹ AᵀGGᵀA (AᵀA)⁻¹ and σ² from the
// residuals, E‖r‖² = σ² tr(M GGᵀ M) with M = I − A(AᵀA)⁻¹Aᵀ.
LsFit SolveWithCorrelatedNoise(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                               const Eigen::MatrixXd& G) {
  LsFit fit = SolveLeastSquares(A, b);
  const Eigen::MatrixXd N = (A.transpose() * A).inverse();
  const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(A.rows(), A.rows()) - A * N * A.transpose();
  const Eigen::MatrixXd GG = G * G.transpose();
  const double trace = (M * GG * M).trace();
  const Eigen::VectorXd r = A * fit.theta - b;
  const double sigma2 = trace > 0 ? r.squaredNorm() / trace : 0.0;
  const Eigen::MatrixXd cov = sigma2 * N * A.transpose() * GG * A * N;
  fit.std_error = cov.diagonal().cwiseMax(0.0).cwiseSqrt();
  return fit;
}

double Sign(double x) { return x > 0 ? 1.0 : x < 0 ? -1.0 : 0.0; }

// sgn ω = sgn U needs inputs that do not swing through zero (IdentifyMotor).
void RequireOneSign(const std::vector<IdDataSet>& sets, int input) {
  for (const IdDataSet& s : sets) {
    double lo = 0, hi = 0;
    for (const IdSample& x : s) {
      lo = std::min(lo, x.u[input]);
      hi = std::max(hi, x.u[input]);
    }
    // A step from the D/A's half-LSB at zero to −0.4 V reverses the creep
    // within a millisecond; an input swinging through zero does not.
    if (lo <= -kMinInputV && hi >= kMinInputV) {
      throw std::invalid_argument("motor identification takes step tests: an input of " +
                                  std::to_string(lo) + " to " + std::to_string(hi) +
                                  " V swings through zero, and then sgn ω is not sgn U");
    }
  }
}

// The modulating function g(τ) = sin⁴(π τ / T) of a window of frames a..b
// (T = t_b − t_a) at frame k: g, g' and g'' times the frame's trapezoid
// weight, divided by ∫g = 3T/8 so that a row is a mean over its window, in
// the units of the equation. g, g' and g'' vanish at both ends, where the
// trapezoid rule is then accurate to high order.
struct Modulation {
  double g, g1, g2;
};
Modulation ModulationAt(const IdDataSet& s, std::size_t a, std::size_t b, std::size_t k) {
  const double span = s[b].t_s - s[a].t_s, h = span / static_cast<double>(b - a);
  const double q = ((k == a || k == b) ? 0.5 * h : h) / (3.0 * span / 8.0);
  const double x = M_PI * (s[k].t_s - s[a].t_s) / span, c = M_PI / span;
  const double sn = std::sin(x), cs = std::cos(x);
  return {q * sn * sn * sn * sn, q * 4 * sn * sn * sn * cs * c,
          q * (12 * sn * sn * cs * cs - 4 * sn * sn * sn * sn) * c * c};
}

// An equation whose left side is an angle's second derivative, φ̈ = Σ θ_j
// c_j, against modulating functions (IdentifyMotor; the hovercraft's yaw
// (55), ṙ = θ̈): each column c_j is an input, the sign of an input or the
// angle's rate, times a sign, and every term is integrated by parts onto g:
//   ∫ g φ̈ = ∫ g'' φ,   ∫ g U = −∫ g' ∫U,   ∫ g φ̇ = −∫ g' φ.
// The rows of all data sets, with each row's weights on the frames' angles.
class ModulatedAngleEquation {
 public:
  enum class Kind { kInput, kSgnInput, kRate };
  struct Column {
    std::string name;
    Kind kind;
    int input = 0;  // kInput, kSgnInput
    double sign = 1.0;
  };
  ModulatedAngleEquation(std::vector<Column> columns, int kernel_frames)
      : columns_(std::move(columns)), L_(std::max(8, kernel_frames)), hop_(std::max(1, L_ / 4)) {}

  // The windows of one data set, with the angle φ per frame (unwrapped).
  void Add(const IdDataSet& s, const std::vector<double>& phi) {
    const int p = static_cast<int>(columns_.size());
    for (std::size_t a = 0; a + L_ < s.size(); a += hop_) {
      const std::size_t b = a + L_;
      if (!Even(s, a, b)) continue;
      Eigen::VectorXd row = Eigen::VectorXd::Zero(p);
      double target = 0.0;
      std::vector<std::pair<int, double>> t2, t1;
      for (std::size_t k = a; k <= b; ++k) {
        const Modulation m = ModulationAt(s, a, b, k);
        target += m.g2 * phi[k];
        for (int j = 0; j < p; ++j) {
          const Column& col = columns_[j];
          const double f = col.kind == Kind::kInput      ? s[k].u_integral[col.input]
                           : col.kind == Kind::kSgnInput ? s[k].sgn_u_integral[col.input]
                                                         : phi[k];
          row[j] -= col.sign * m.g1 * f;
        }
        t2.push_back({frames_ + static_cast<int>(k), m.g2});
        t1.push_back({frames_ + static_cast<int>(k), m.g1});
      }
      rows_.push_back(row);
      targets_.push_back(target);
      w2_.push_back(std::move(t2));
      w1_.push_back(std::move(t1));
    }
    frames_ += static_cast<int>(s.size());
  }

  // The estimates under the columns' names; a column that never moves (an
  // input no data set drives) is left out, as in Solve.
  void Solve(ParamSet* out) const {
    const int n = static_cast<int>(rows_.size());
    std::vector<int> keep;
    for (int j = 0; j < static_cast<int>(columns_.size()); ++j) {
      double m = 0.0;
      for (const Eigen::VectorXd& r : rows_) m = std::max(m, std::abs(r[j]));
      if (m >= (columns_[j].kind == Kind::kRate ? kMinState : kMinInputV)) keep.push_back(j);
    }
    const int p = static_cast<int>(keep.size());
    if (p == 0 || n <= p) return;
    Eigen::MatrixXd A(n, p);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < p; ++j) A(i, j) = rows_[i][keep[j]];
      b[i] = targets_[i];
    }
    const LsFit first = SolveLeastSquares(A, b);
    // The residual's noise: the target's angles, less each rate column's
    // (its estimate times its weights on the same angles).
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, frames_);
    for (int i = 0; i < n; ++i) {
      for (const auto& [k, w] : w2_[i]) G(i, k) += w;
      for (int j = 0; j < p; ++j) {
        if (columns_[keep[j]].kind != Kind::kRate) continue;
        for (const auto& [k, w] : w1_[i]) G(i, k) += first.theta[j] * columns_[keep[j]].sign * w;
      }
    }
    const LsFit fit = SolveWithCorrelatedNoise(A, b, G);
    for (int j = 0; j < p; ++j) {
      (*out)[columns_[keep[j]].name] = {fit.theta[j], fit.std_error[j]};
    }
  }

 private:
  std::vector<Column> columns_;
  int L_, hop_;
  std::vector<Eigen::VectorXd> rows_;
  std::vector<double> targets_;
  std::vector<std::vector<std::pair<int, double>>> w2_, w1_;  // (frame, weight)
  int frames_ = 0;
};

// The surge and sway equations of (55) turned to the world frame, where they
// need no yaw rate: with h = (cos θ, sin θ), h⊥ = (−sin θ, cos θ), u = hᵀṗ
// and v = h⊥ᵀṗ,
//   p̈ = (u̇ − v r) h + (v̇ + u r) h⊥ = p4 U_hM h − p5 u h − p6 v h⊥,
// against modulating functions (two rows per window, x and y):
//   ∫ g'' p = p4 ∫ g U_hM h − p5 ∫ g u h − p6 ∫ g v h⊥.
// The velocities are the central differences of the camera's positions (as
// the camera's own). Each row is, to first order, linear in the camera's
// white noise on x, y (σ_p) and θ (σ_θ), which gives the standard errors as
// in ModulatedAngleEquation; θ matters most through v, the small sway speed
// (δv = −u δθ).
class ModulatedPlanarEquation {
 public:
  ModulatedPlanarEquation(int kernel_frames, double sigma_position_m, double sigma_angle_rad)
      : L_(std::max(8, kernel_frames)),
        hop_(std::max(1, L_ / 4)),
        sigma_{sigma_position_m, sigma_position_m, sigma_angle_rad} {}

  void Add(const IdDataSet& s) {
    const std::size_t n = s.size();
    if (n < 3) return;
    bool driven = false;
    for (const IdSample& x : s) driven = driven || std::abs(x.u[0]) >= kMinInputV;
    if (!driven) return;  // no main fan: the positions hold only noise
    const std::vector<double> theta = Unwrapped(s);
    // The noise of frame k: x at 3(base + k), y at +1, θ at +2.
    const int base = frames_;
    for (std::size_t a = 1; a + L_ + 1 < n; a += hop_) {
      const std::size_t b = a + L_;
      if (!Even(s, a - 1, b + 1)) continue;
      const double h = (s[b].t_s - s[a].t_s) / L_;
      Eigen::Matrix<double, 2, 3> rows = Eigen::Matrix<double, 2, 3>::Zero();
      Eigen::Vector2d target = Eigen::Vector2d::Zero();
      // Per row i: the noise weights of the target and of each column.
      std::map<int, double> w[2][4];
      for (std::size_t k = a; k <= b; ++k) {
        const Modulation m = ModulationAt(s, a, b, k);
        const Eigen::Vector2d hd(std::cos(theta[k]), std::sin(theta[k]));
        const Eigen::Vector2d hp(-hd[1], hd[0]);
        const Eigen::Vector2d vel((s[k + 1].x - s[k - 1].x) / (2 * h),
                                  (s[k + 1].y - s[k - 1].y) / (2 * h));
        // The input at the frame: the mean of its two frame intervals
        // (exact integrals from the radio's frames).
        const double um = (s[k].u_integral[0] - s[k - 1].u_integral[0]) / h;
        const double up = k < b ? (s[k + 1].u_integral[0] - s[k].u_integral[0]) / h : um;
        const double U = 0.5 * (um + up);
        const double u = hd.dot(vel), v = hp.dot(vel);
        const int kx = 3 * (base + static_cast<int>(k));
        for (int i = 0; i < 2; ++i) {
          const double qg = m.g;
          target[i] += m.g2 * (i == 0 ? s[k].x : s[k].y);
          rows(i, 0) += qg * U * hd[i];
          rows(i, 1) -= qg * u * hd[i];
          rows(i, 2) -= qg * v * hp[i];
          w[i][0][kx + i] += m.g2;
          // Through h: ∂h/∂θ = h⊥, ∂h⊥/∂θ = −h, ∂u/∂θ = v, ∂v/∂θ = −u.
          w[i][1][kx + 2] += qg * U * hp[i];
          w[i][2][kx + 2] -= qg * (v * hd[i] + u * hp[i]);
          w[i][3][kx + 2] -= qg * (-u * hp[i] - v * hd[i]);
          // Through the central differences: u = hᵀ(p_{k+1} − p_{k−1})/2h.
          for (int j = 0; j < 2; ++j) {
            const double du = hd[j] / (2 * h), dv = hp[j] / (2 * h);
            w[i][2][kx + 3 + j] -= qg * hd[i] * du;
            w[i][2][kx - 3 + j] += qg * hd[i] * du;
            w[i][3][kx + 3 + j] -= qg * hp[i] * dv;
            w[i][3][kx - 3 + j] += qg * hp[i] * dv;
          }
        }
      }
      for (int i = 0; i < 2; ++i) {
        rows_.push_back(rows.row(i).transpose());
        targets_.push_back(target[i]);
        weights_.push_back({w[i][0], w[i][1], w[i][2], w[i][3]});
      }
    }
    frames_ += static_cast<int>(n);
  }

  void Solve(ParamSet* out) const {
    const int n = static_cast<int>(rows_.size());
    if (n <= 3) return;
    Eigen::MatrixXd A(n, 3);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) {
      A.row(i) = rows_[i].transpose();
      b[i] = targets_[i];
    }
    const LsFit first = SolveLeastSquares(A, b);
    // The residual b − Aθ: the target's noise less θ_j times column j's, in
    // units of each noise's σ (so that n is white with unit variance).
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, 3 * frames_);
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < 4; ++c) {
        const double f = c == 0 ? 1.0 : -first.theta[c - 1];
        for (const auto& [k, wk] : weights_[i][c]) G(i, k) += f * wk * sigma_[k % 3];
      }
    }
    const LsFit fit = SolveWithCorrelatedNoise(A, b, G);
    const char* names[3] = {"p4", "p5", "p6"};
    for (int j = 0; j < 3; ++j) (*out)[names[j]] = {fit.theta[j], fit.std_error[j]};
  }

 private:
  int L_, hop_;
  std::array<double, 3> sigma_;
  std::vector<Eigen::Vector3d> rows_;
  std::vector<double> targets_;
  std::vector<std::array<std::map<int, double>, 4>> weights_;
  int frames_ = 0;
};

}  // namespace

ParamSet IdentifyHovercraft(const std::vector<IdDataSet>& sets, const IdOptions& opt) {
  ParamSet out;
  if (opt.form == IdForm::kIntegral) {
    // Yaw: ∫g''θ = p1 (−∫g'∫U_hT) − p2 (−∫g'θ) − p3 (−∫g'∫U_hM); surge and
    // sway in the world frame (ModulatedPlanarEquation).
    using K = ModulatedAngleEquation::Kind;
    ModulatedAngleEquation yaw(
        {{"p1", K::kInput, 1, 1.0}, {"p2", K::kRate, 0, -1.0}, {"p3", K::kInput, 0, -1.0}},
        opt.kernel_frames);
    ModulatedPlanarEquation planar(opt.kernel_frames, opt.sigma_position_m, opt.sigma_angle_rad);
    for (const IdDataSet& s : sets) {
      yaw.Add(s, Unwrapped(s));
      planar.Add(s);
    }
    yaw.Solve(&out);
    planar.Solve(&out);
    return out;
  }
  Equation yaw{{"p1", "p2", "p3"}, {}, {}, {true, false, true}};
  Equation surge{{"p4", "p5"}, {}, {}, {true, false}};
  Equation sway{{"p6"}, {}, {}, {false}};
  for (const IdDataSet& s : sets) {
    const std::size_t n = s.size();
    std::vector<double> u(n), v(n), r(n), vr(n), ur(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double c = std::cos(s[k].theta), sn = std::sin(s[k].theta);
      u[k] = c * s[k].vx + sn * s[k].vy;
      v[k] = -sn * s[k].vx + c * s[k].vy;
      r[k] = s[k].vtheta;
      vr[k] = v[k] * r[k];
      ur[k] = -u[k] * r[k];
    }
    // ṙ = p1 U_hT − p2 r − p3 U_hM;  u̇ − v r = p4 U_hM − p5 u;  v̇ + u r = −p6 v.
    // Sway is driven through u r: it needs the main fans.
    AddDerivativeRows(s, {r, {}, {{{}, 1.0, 1}, {r, -1.0}, {{}, -1.0, 0}}, {0, 1}}, &yaw);
    AddDerivativeRows(s, {u, vr, {{{}, 1.0, 0}, {u, -1.0}}, {0}}, &surge);
    AddDerivativeRows(s, {v, ur, {{v, -1.0}}, {0}}, &sway);
  }
  Solve(yaw, &out);
  Solve(surge, &out);
  Solve(sway, &out);
  return out;
}

ParamSet IdentifyWheeled(const std::vector<IdDataSet>& sets, double R, double l,
                         const IdOptions& opt) {
  const bool integral = opt.form == IdForm::kIntegral;
  if (integral) {
    RequireOneSign(sets, 0);
    RequireOneSign(sets, 1);
  }
  using K = ModulatedAngleEquation::Kind;
  ModulatedAngleEquation left_mod({{"a1_left", K::kInput, 0, 1.0},
                                   {"a2_left", K::kRate, 0, -1.0},
                                   {"a3_left", K::kSgnInput, 0, -1.0}},
                                  opt.kernel_frames);
  ModulatedAngleEquation right_mod({{"a1_right", K::kInput, 1, 1.0},
                                    {"a2_right", K::kRate, 0, -1.0},
                                    {"a3_right", K::kSgnInput, 1, -1.0}},
                                   opt.kernel_frames);
  Equation left{{"a1_left", "a2_left", "a3_left"}, {}, {}, {true, false, false}};
  Equation right{{"a1_right", "a2_right", "a3_right"}, {}, {}, {true, false, false}};
  for (const IdDataSet& s : sets) {
    const std::size_t n = s.size();
    if (integral) {
      // Wheel angles from the poses: R(φ_R − φ_L)/(2 l) = θ (unwrapped) and
      // R(φ_R + φ_L)/2 = the distance driven along the heading, exact for
      // the straight runs and turns on the spot of IC#3 and IC#4.
      std::vector<double> phl(n), phr(n);
      double along = 0.0, turned = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        if (k > 0) {
          const double step = std::remainder(s[k].theta - s[k - 1].theta, 2 * M_PI);
          const double mid = s[k - 1].theta + 0.5 * step;
          along += (s[k].x - s[k - 1].x) * std::cos(mid) + (s[k].y - s[k - 1].y) * std::sin(mid);
          turned += step;
        }
        phl[k] = (along - l * turned) / R;
        phr[k] = (along + l * turned) / R;
      }
      left_mod.Add(s, phl);
      right_mod.Add(s, phr);
      continue;
    }
    std::vector<double> wl(n), wr(n), sl(n), sr(n);
    for (std::size_t k = 0; k < n; ++k) {
      // (39) inverted: v = ẋ cos θ + ẏ sin θ, ω_R,L = (v ± l θ̇)/R.
      const double v = s[k].vx * std::cos(s[k].theta) + s[k].vy * std::sin(s[k].theta);
      wl[k] = (v - l * s[k].vtheta) / R;
      wr[k] = (v + l * s[k].vtheta) / R;
      sl[k] = Sign(wl[k]);
      sr[k] = Sign(wr[k]);
    }
    // ω̇ = a1 U − a2 ω − a3 sgn(ω), per wheel (44).
    AddDerivativeRows(s, {wl, {}, {{{}, 1.0, 0}, {wl, -1.0}, {sl, -1.0}}, {0}}, &left);
    AddDerivativeRows(s, {wr, {}, {{{}, 1.0, 1}, {wr, -1.0}, {sr, -1.0}}, {1}}, &right);
  }
  ParamSet out;
  if (integral) {
    left_mod.Solve(&out);
    right_mod.Solve(&out);
  } else {
    Solve(left, &out);
    Solve(right, &out);
  }
  return out;
}

ParamSet IdentifyMotor(const std::vector<IdDataSet>& sets, const IdOptions& opt) {
  RequireOneSign(sets, 0);
  ParamSet out;
  if (opt.form == IdForm::kDerivative) {
    Equation eq{{"a1", "a2", "a3"}, {}, {}, {true, false, true}};
    for (const IdDataSet& s : sets) {
      std::vector<double> w(s.size()), sg(s.size());
      for (std::size_t k = 0; k < s.size(); ++k) {
        w[k] = s[k].vtheta;
        sg[k] = Sign(s[k].u[0]);
      }
      AddDerivativeRows(s, {w, {}, {{{}, 1.0, 0}, {w, -1.0}, {sg, -1.0}}, {0}}, &eq);
    }
    Solve(eq, &out);
    return out;
  }
  using K = ModulatedAngleEquation::Kind;
  ModulatedAngleEquation eq(
      {{"a1", K::kInput, 0, 1.0}, {"a2", K::kRate, 0, -1.0}, {"a3", K::kSgnInput, 0, -1.0}},
      opt.kernel_frames);
  for (const IdDataSet& s : sets) eq.Add(s, Unwrapped(s));
  eq.Solve(&out);
  return out;
}

namespace {

// A CSV file as its header's column names and rows of numbers (an empty cell
// is NaN).
struct Table {
  std::map<std::string, int> column;
  std::vector<std::vector<double>> rows;
  double At(std::size_t row, const std::string& name) const { return rows[row][column.at(name)]; }
};

Table ReadTable(const std::string& path, const std::vector<std::string>& needed) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  Table t;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file");
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) {
    t.column[name] = static_cast<int>(t.column.size());
  }
  for (const std::string& n : needed) {
    if (!t.column.count(n)) throw std::runtime_error(path + ": no column '" + n + "'");
  }
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) {
      try {
        row.push_back(cell.empty() ? NAN : std::stod(cell));
      } catch (const std::exception&) {
        throw std::runtime_error(path + ": line " + std::to_string(line_no) + ": '" + cell +
                                 "' is not a number");
      }
    }
    row.resize(t.column.size(), NAN);
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace

IdDataSet LoadDataSet(const std::string& vision_csv, const std::string& radio_csv, int vehicle,
                      double delay_s) {
  const Table radio = ReadTable(radio_csv, {"t_us", "vehicle", "v0", "v1"});
  std::vector<std::pair<double, Eigen::Vector2d>> frames;  // radio output by time
  for (std::size_t i = 0; i < radio.rows.size(); ++i) {
    if (static_cast<int>(radio.At(i, "vehicle")) != vehicle) continue;
    const double lost = radio.column.count("lost") ? radio.At(i, "lost") : 0.0;
    if (lost == 1.0) continue;  // never reached the plant: the previous one holds
    frames.push_back({radio.At(i, "t_us") * 1e-6 + delay_s,
                      Eigen::Vector2d(radio.At(i, "v0"), radio.At(i, "v1"))});
  }
  const Table vision =
      ReadTable(vision_csv, {"vehicle", "capture_us", "x", "y", "theta", "vx", "vy", "vtheta"});
  IdDataSet out;
  std::size_t f = 0;
  // ∫ u dt, exact for the piecewise-constant output (each frame holds until
  // the next reaches the plant).
  Eigen::Vector2d integral = Eigen::Vector2d::Zero(), sgn_integral = Eigen::Vector2d::Zero();
  double integral_t = NAN;
  std::size_t integral_f = 0;
  for (std::size_t i = 0; i < vision.rows.size(); ++i) {
    if (static_cast<int>(vision.At(i, "vehicle")) != vehicle) continue;
    IdSample s;
    s.t_s = vision.At(i, "capture_us") * 1e-6;
    s.x = vision.At(i, "x");
    s.y = vision.At(i, "y");
    s.theta = vision.At(i, "theta");
    s.vx = vision.At(i, "vx");
    s.vy = vision.At(i, "vy");
    s.vtheta = vision.At(i, "vtheta");
    while (f + 1 < frames.size() && frames[f + 1].first <= s.t_s) ++f;
    if (!frames.empty() && frames[f].first <= s.t_s) s.u = frames[f].second;
    if (std::isnan(s.u[1])) s.u[1] = 0.0;  // one-input models
    if (std::isnan(integral_t)) {
      integral_t = s.t_s;
      integral_f = f;
    }
    for (; integral_t < s.t_s;) {
      // The frame in force at integral_t, until the next one or this sample.
      while (integral_f + 1 < frames.size() && frames[integral_f + 1].first <= integral_t) {
        ++integral_f;
      }
      const bool any = !frames.empty() && frames[integral_f].first <= integral_t;
      // Before the first frame the input is zero until that frame.
      const double until = !any && !frames.empty() ? std::min(s.t_s, frames[integral_f].first)
                           : integral_f + 1 < frames.size()
                               ? std::min(s.t_s, frames[integral_f + 1].first)
                               : s.t_s;
      Eigen::Vector2d level = any ? frames[integral_f].second : Eigen::Vector2d::Zero();
      if (std::isnan(level[1])) level[1] = 0.0;
      integral += level * (until - integral_t);
      sgn_integral += level.cwiseSign() * (until - integral_t);
      integral_t = until;
    }
    s.u_integral = integral;
    s.sgn_u_integral = sgn_integral;
    out.push_back(s);
  }
  if (out.empty()) {
    throw std::runtime_error(vision_csv + ": no frames of vehicle " + std::to_string(vehicle));
  }
  if (frames.empty()) {
    throw std::runtime_error(radio_csv + ": no radio frames of vehicle " + std::to_string(vehicle));
  }
  return out;
}

BenchDataSet LoadBenchDataSet(const std::string& plant_csv, int vehicle) {
  const Table plant = ReadTable(plant_csv, {"t_us", "vehicle", "s0", "u0"});
  BenchDataSet out;
  for (std::size_t i = 0; i < plant.rows.size(); ++i) {
    if (static_cast<int>(plant.At(i, "vehicle")) != vehicle) continue;
    out.push_back({plant.At(i, "t_us") * 1e-6, plant.At(i, "u0"), plant.At(i, "s0")});
  }
  if (out.empty()) {
    throw std::runtime_error(plant_csv + ": no samples of vehicle " + std::to_string(vehicle));
  }
  return out;
}

ParamSet IdentifyFanMap(const std::vector<BenchDataSet>& sets, double settle_s) {
  constexpr double kLevelV = FanMap::kLevelV;  // U_level (53), K_ratio signed
  std::vector<Eigen::Matrix<double, 5, 1>> rows;
  std::vector<double> targets;
  std::set<long> levels;  // distinct nonzero inputs, in mV
  for (const BenchDataSet& s : sets) {
    double held_since = s.empty() ? 0.0 : s.front().t_s;
    for (std::size_t k = 0; k < s.size(); ++k) {
      if (k > 0 && std::abs(s[k].u_h_v - s[k - 1].u_h_v) > 1e-6) held_since = s[k - 1].t_s;
      if (s[k].t_s - held_since < settle_s) continue;
      Eigen::Matrix<double, 5, 1> row;
      double p = 1.0;
      for (int i = 0; i < 5; ++i) row[i] = p *= s[k].u_h_v;
      rows.push_back(row);
      targets.push_back(s[k].motor_v / kLevelV);
      if (std::abs(s[k].u_h_v) >= kMinInputV) levels.insert(std::lround(s[k].u_h_v * 1e3));
    }
  }
  ParamSet out;
  if (levels.size() < 5) return out;
  Eigen::MatrixXd A(rows.size(), 5);
  Eigen::VectorXd b(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    A.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
    b[static_cast<Eigen::Index>(i)] = targets[i];
  }
  const LsFit fit = SolveLeastSquares(A, b);
  const char* names[5] = {"b1", "b2", "b3", "b4", "b5"};
  for (int j = 0; j < 5; ++j) out[names[j]] = {fit.theta[j], fit.std_error[j]};
  return out;
}

}  // namespace drhc

namespace drhc {

const ParamFields<HovercraftParams>& IdentifiedFields(const HovercraftParams*) {
  static const ParamFields<HovercraftParams> f = {
      {"p1", &HovercraftParams::p1}, {"p2", &HovercraftParams::p2}, {"p3", &HovercraftParams::p3},
      {"p4", &HovercraftParams::p4}, {"p5", &HovercraftParams::p5}, {"p6", &HovercraftParams::p6}};
  return f;
}

std::vector<std::string> IdentifiedNames(ModelKind kind) {
  std::vector<std::string> names;
  const auto add = [&](const auto& fields) {
    for (const auto& f : fields) names.push_back(f.first);
  };
  switch (kind) {
    case ModelKind::kHovercraft:
      add(IdentifiedFields(static_cast<const HovercraftParams*>(nullptr)));
      break;
    case ModelKind::kWheeled:
      add(IdentifiedFields(static_cast<const WheeledParams*>(nullptr)));
      break;
    case ModelKind::kMotor:
      add(IdentifiedFields(static_cast<const MotorParams*>(nullptr)));
      break;
    case ModelKind::kFan:
      add(IdentifiedFields(static_cast<const FanBenchParams*>(nullptr)));
      break;
    case ModelKind::kAngle:
      break;
  }
  return names;
}

const ParamFields<WheeledParams>& IdentifiedFields(const WheeledParams*) {
  static const ParamFields<WheeledParams> f = {
      {"a1_left", &WheeledParams::a1_left},   {"a2_left", &WheeledParams::a2_left},
      {"a3_left", &WheeledParams::a3_left},   {"a1_right", &WheeledParams::a1_right},
      {"a2_right", &WheeledParams::a2_right}, {"a3_right", &WheeledParams::a3_right}};
  return f;
}

const ParamFields<FanBenchParams>& IdentifiedFields(const FanBenchParams*) {
  static const ParamFields<FanBenchParams> f = {{"b1", &FanBenchParams::b1},
                                                {"b2", &FanBenchParams::b2},
                                                {"b3", &FanBenchParams::b3},
                                                {"b4", &FanBenchParams::b4},
                                                {"b5", &FanBenchParams::b5}};
  return f;
}

const ParamFields<MotorParams>& IdentifiedFields(const MotorParams*) {
  static const ParamFields<MotorParams> f = {
      {"a1", &MotorParams::a1}, {"a2", &MotorParams::a2}, {"a3", &MotorParams::a3}};
  return f;
}

namespace {

template <class Model>
typename Model::State StartState(const IdSample& s);
template <>
WheeledModel::State StartState<WheeledModel>(const IdSample& s) {
  WheeledModel::State x;
  x << s.x, s.y, s.theta, 0, 0;
  return x;
}
template <>
HovercraftModel::State StartState<HovercraftModel>(const IdSample& s) {
  HovercraftModel::State x;
  x << 0, 0, 0, s.x, s.y, s.theta;
  return x;
}
template <>
MotorModel::State StartState<MotorModel>(const IdSample& s) {
  return MotorModel::State(0.0, s.theta);
}

// Where a model keeps the camera's pose and its heading rate; a rig motor
// has no position (its cross bar's centre stays put).
template <class Model>
struct ValidationLayout {
  static constexpr bool kHasPosition = true;
  static constexpr PositionIndex kPos = ModelLayout<Model>::kPos;
  static constexpr int kTheta = ModelLayout<Model>::kTheta;
};
template <>
struct ValidationLayout<MotorModel> {
  static constexpr bool kHasPosition = false;  // so no kPos: it is never read
  static constexpr int kTheta = MotorModel::kPhi;
};

}  // namespace

template <class Model>
ValidationResult Validate(const Model& model, const IdDataSet& run) {
  ValidationResult out;
  constexpr double kStep = 1e-3;
  using Layout = ValidationLayout<Model>;
  constexpr int th = Layout::kTheta;
  typename Model::State x = StartState<Model>(run.front());
  const std::vector<double> theta = Unwrapped(run);
  double sq_pos = 0, sq_th = 0, sq_rate = 0;
  for (std::size_t k = 0; k < run.size(); ++k) {
    // Over each frame interval the input's mean, exact from the radio's
    // frames (the plant saw two or so 20 ms radio frames per 40 ms).
    typename Model::Input u_prev = run[0].u.template head<Model::kNu>();
    if (k > 0) {
      u_prev = ((run[k].u_integral - run[k - 1].u_integral) / (run[k].t_s - run[k - 1].t_s))
                   .template head<Model::kNu>();
      for (double t = run[k - 1].t_s; t < run[k].t_s - 1e-9; t += kStep) {
        const double h = std::min(kStep, run[k].t_s - t);
        const typename Model::State before = x;
        x = Rk4Step(model, x, u_prev, h);
        model.ApplyStiction(before, u_prev, &x);
      }
    }
    double sim_x = 0, sim_y = 0;
    if constexpr (Layout::kHasPosition) {
      sim_x = x[Layout::kPos.x];
      sim_y = x[Layout::kPos.y];
      const double ex = sim_x - run[k].x, ey = sim_y - run[k].y;
      sq_pos += ex * ex + ey * ey;
    }
    const double et = x[th] - theta[k];
    const double rate = model.f(x, u_prev)[th];
    const double er = rate - run[k].vtheta;
    sq_th += et * et;
    sq_rate += er * er;
    out.trace.push_back({run[k].t_s, Layout::kHasPosition ? run[k].x : 0.0,
                         Layout::kHasPosition ? run[k].y : 0.0, theta[k], sim_x, sim_y, x[th],
                         run[k].vtheta, rate});
  }
  out.position_rms_m = std::sqrt(sq_pos / run.size());
  out.heading_rms_rad = std::sqrt(sq_th / run.size());
  out.rate_rms_rad_s = std::sqrt(sq_rate / run.size());
  return out;
}

template ValidationResult Validate<WheeledModel>(const WheeledModel&, const IdDataSet&);
template ValidationResult Validate<HovercraftModel>(const HovercraftModel&, const IdDataSet&);
template ValidationResult Validate<MotorModel>(const MotorModel&, const IdDataSet&);

}  // namespace drhc
