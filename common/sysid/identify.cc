#include "common/sysid/identify.h"

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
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
  // The signal's running integral from the first frame, when known better
  // than the trapezoid rule gives it (a wheel's angle from the poses).
  std::vector<double> cumulative = {};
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

// Trapezoid integral of f over frames a..b.
double Integral(const IdDataSet& s, const std::vector<double>& f, std::size_t a, std::size_t b) {
  double sum = 0.0;
  for (std::size_t k = a; k < b; ++k) sum += 0.5 * (f[k] + f[k + 1]) * (s[k + 1].t_s - s[k].t_s);
  return sum;
}

// Whether frames a..b are evenly spaced (no dropped frame in the window).
bool Even(const IdDataSet& s, std::size_t a, std::size_t b) {
  const double h = s[a + 1].t_s - s[a].t_s;
  for (std::size_t k = a; k < b; ++k) {
    if (std::abs(s[k + 1].t_s - s[k].t_s - h) > 1e-4) return false;
  }
  return h > 0;
}

void AddRows(const IdDataSet& s, const Signals& g, const IdOptions& opt, Equation* eq) {
  const std::size_t n = s.size();
  bool excited = false;
  for (const int i : g.exciting_inputs) {
    for (const IdSample& x : s) excited = excited || std::abs(x.u[i]) >= kMinInputV;
  }
  if (!excited) return;
  const auto value = [&](const Regressor& r, std::size_t k) {
    return r.sign * (r.input >= 0 ? s[k].u[r.input] : r.values[k]);
  };
  if (opt.form == IdForm::kDerivative) {
    const auto dy = CentralDifference(s, g.y);
    for (std::size_t k = 0; k < n; ++k) {
      if (!dy[k] || !InputSteady(s, k)) continue;
      Eigen::VectorXd row(g.regressors.size());
      for (std::size_t j = 0; j < g.regressors.size(); ++j) row[j] = value(g.regressors[j], k);
      eq->rows.push_back(row);
      eq->targets.push_back(*dy[k] - (g.c.empty() ? 0.0 : g.c[k]));
    }
    return;
  }
  const std::size_t w = static_cast<std::size_t>(std::max(1, opt.window_frames));
  for (std::size_t a = 0; a + w < n; a += w) {
    const std::size_t b = a + w;
    if (!Even(s, a, b)) continue;
    Eigen::VectorXd row(g.regressors.size());
    for (std::size_t j = 0; j < g.regressors.size(); ++j) {
      const Regressor& r = g.regressors[j];
      row[j] = r.input >= 0 ? r.sign * (s[b].u_integral[r.input] - s[a].u_integral[r.input])
               : !r.cumulative.empty() ? r.sign * (r.cumulative[b] - r.cumulative[a])
                                       : r.sign * Integral(s, r.values, a, b);
    }
    // Divided by the window's length: means over it, in the units of the
    // derivative form (so the identifiability thresholds read the same).
    const double span = s[b].t_s - s[a].t_s;
    eq->rows.push_back(row / span);
    eq->targets.push_back((g.y[b] - g.y[a] - (g.c.empty() ? 0.0 : Integral(s, g.c, a, b))) / span);
  }
}

}  // namespace

ParamSet IdentifyHovercraft(const std::vector<IdDataSet>& sets, const IdOptions& opt) {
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
    AddRows(s, {r, {}, {{{}, 1.0, 1}, {r, -1.0}, {{}, -1.0, 0}}, {0, 1}}, opt, &yaw);
    AddRows(s, {u, vr, {{{}, 1.0, 0}, {u, -1.0}}, {0}}, opt, &surge);
    AddRows(s, {v, ur, {{v, -1.0}}, {0}}, opt, &sway);
  }
  ParamSet out;
  Solve(yaw, &out);
  Solve(surge, &out);
  Solve(sway, &out);
  return out;
}


namespace {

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

}  // namespace

namespace {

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

// (43) for one motor against modulating functions (IdentifyMotor): the rows
// of all data sets, with each row's weights on the frames' angles.
class ModulatedMotorRows {
 public:
  explicit ModulatedMotorRows(int kernel_frames)
      : L_(std::max(8, kernel_frames)), hop_(std::max(1, L_ / 4)) {}

  // The windows of one data set: the wheel's unwrapped angle per frame and
  // the input that drives it.
  void Add(const IdDataSet& s, const std::vector<double>& phi, int input) {
    for (std::size_t a = 0; a + L_ < s.size(); a += hop_) {
      const std::size_t b = a + L_;
      if (!Even(s, a, b)) continue;
      const double span = s[b].t_s - s[a].t_s, h = span / L_;
      // Divided by ∫g = 3L/8: means over the window, in the units of (43).
      const double mean = 3.0 * span / 8.0;
      Eigen::Vector3d row = Eigen::Vector3d::Zero();
      double target = 0.0;
      std::vector<std::pair<int, double>> t2, t1;
      for (std::size_t k = a; k <= b; ++k) {
        // Trapezoid weights; g, g' and g'' vanish at both ends, where the
        // trapezoid rule is then accurate to high order.
        const double q = ((k == a || k == b) ? 0.5 * h : h) / mean;
        const double x = M_PI * (s[k].t_s - s[a].t_s) / span, c = M_PI / span;
        const double sn = std::sin(x), cs = std::cos(x);
        const double g1 = 4 * sn * sn * sn * cs * c;                                 // g'
        const double g2 = (12 * sn * sn * cs * cs - 4 * sn * sn * sn * sn) * c * c;  // g''
        target += q * g2 * phi[k];
        row[0] -= q * g1 * s[k].u_integral[input];
        row[1] += q * g1 * phi[k];
        row[2] += q * g1 * s[k].sgn_u_integral[input];
        t2.push_back({frames_ + static_cast<int>(k), q * g2});
        t1.push_back({frames_ + static_cast<int>(k), q * g1});
      }
      rows_.push_back(row);
      targets_.push_back(target);
      w2_.push_back(std::move(t2));
      w1_.push_back(std::move(t1));
    }
    frames_ += static_cast<int>(s.size());
  }

  // a1, a2, a3 under the given names; nothing if the input never drove.
  void Solve(const std::array<std::string, 3>& names, ParamSet* out) const {
    const int n = static_cast<int>(rows_.size());
    if (n <= 3) return;
    Eigen::MatrixXd A(n, 3);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) {
      A.row(i) = rows_[i].transpose();
      b[i] = targets_[i];
    }
    if (A.col(0).cwiseAbs().maxCoeff() < kMinInputV) return;
    const LsFit first = SolveLeastSquares(A, b);
    // The residual's noise: the target's angles less a2 times the a2
    // column's (both carry the camera's noise on φ).
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, frames_);
    for (int i = 0; i < n; ++i) {
      for (const auto& [k, w] : w2_[i]) G(i, k) += w;
      for (const auto& [k, w] : w1_[i]) G(i, k) -= first.theta[1] * w;
    }
    const LsFit fit = SolveWithCorrelatedNoise(A, b, G);
    for (int j = 0; j < 3; ++j) (*out)[names[j]] = {fit.theta[j], fit.std_error[j]};
  }

 private:
  int L_, hop_;
  std::vector<Eigen::Vector3d> rows_;
  std::vector<double> targets_;
  std::vector<std::vector<std::pair<int, double>>> w2_, w1_;  // (frame, weight)
  int frames_ = 0;
};

}  // namespace

ParamSet IdentifyMotor(const std::vector<IdDataSet>& sets, const IdOptions& opt) {
  RequireOneSign(sets, 0);
  ParamSet out;
  if (opt.form == IdForm::kDerivative) {
    Equation eq{{"a1", "a2", "a3"}, {}, {}, {true, false, true}};
    for (const IdDataSet& s : sets) {
      std::vector<double> w(s.size()), sg(s.size());
      for (std::size_t k = 0; k < s.size(); ++k) {
        w[k] = s[k].vtheta;
        sg[k] = s[k].u[0] > 0 ? 1.0 : s[k].u[0] < 0 ? -1.0 : 0.0;
      }
      AddRows(s, {w, {}, {{{}, 1.0, 0}, {w, -1.0, -1, Unwrapped(s)}, {sg, -1.0}}, {0}}, opt, &eq);
    }
    Solve(eq, &out);
    return out;
  }
  ModulatedMotorRows rows(opt.kernel_frames);
  for (const IdDataSet& s : sets) rows.Add(s, Unwrapped(s), 0);
  rows.Solve({"a1", "a2", "a3"}, &out);
  return out;
}

ParamSet IdentifyWheeled(const std::vector<IdDataSet>& sets, double R, double l,
                         const IdOptions& opt) {
  Equation left{{"a1_left", "a2_left", "a3_left"}, {}, {}, {true, false, false}};
  Equation right{{"a1_right", "a2_right", "a3_right"}, {}, {}, {true, false, false}};
  const auto sgn = [](double w) { return w > 0 ? 1.0 : w < 0 ? -1.0 : 0.0; };
  for (const IdDataSet& s : sets) {
    const std::size_t n = s.size();
    std::vector<double> wl(n), wr(n), sl(n), sr(n), phl(n), phr(n);
    // Wheel angles from the poses: R(φ_R − φ_L)/(2 l) = θ (unwrapped) and
    // R(φ_R + φ_L)/2 = the distance driven along the heading, exact for the
    // straight runs and turns on the spot of IC#3 and IC#4.
    double along = 0.0, turned = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      if (k > 0) {
        const double mid =
            s[k - 1].theta + 0.5 * std::remainder(s[k].theta - s[k - 1].theta, 2 * M_PI);
        along += (s[k].x - s[k - 1].x) * std::cos(mid) + (s[k].y - s[k - 1].y) * std::sin(mid);
        turned += std::remainder(s[k].theta - s[k - 1].theta, 2 * M_PI);
      }
      phl[k] = (along - l * turned) / R;
      phr[k] = (along + l * turned) / R;
    }
    for (std::size_t k = 0; k < n; ++k) {
      // (39) inverted: v = ẋ cos θ + ẏ sin θ, ω_R,L = (v ± l θ̇)/R.
      const double v = s[k].vx * std::cos(s[k].theta) + s[k].vy * std::sin(s[k].theta);
      wl[k] = (v - l * s[k].vtheta) / R;
      wr[k] = (v + l * s[k].vtheta) / R;
      sl[k] = sgn(wl[k]);
      sr[k] = sgn(wr[k]);
    }
    // ω̇ = a1 U − a2 ω − a3 sgn(ω), per wheel (44).
    AddRows(s, {wl, {}, {{{}, 1.0, 0}, {wl, -1.0, -1, phl}, {sl, -1.0}}, {0}}, opt, &left);
    AddRows(s, {wr, {}, {{{}, 1.0, 1}, {wr, -1.0, -1, phr}, {sr, -1.0}}, {1}}, opt, &right);
  }
  ParamSet out;
  Solve(left, &out);
  Solve(right, &out);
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

}  // namespace drhc

namespace drhc {

const ParamFields<HovercraftParams>& IdentifiedFields(const HovercraftParams*) {
  static const ParamFields<HovercraftParams> f = {
      {"p1", &HovercraftParams::p1}, {"p2", &HovercraftParams::p2}, {"p3", &HovercraftParams::p3},
      {"p4", &HovercraftParams::p4}, {"p5", &HovercraftParams::p5}, {"p6", &HovercraftParams::p6}};
  return f;
}

std::vector<std::string> IdentifiedNames(const std::string& model) {
  std::vector<std::string> names;
  const auto add = [&](const auto& fields) {
    for (const auto& f : fields) names.push_back(f.first);
  };
  if (model == "hovercraft") add(IdentifiedFields(static_cast<const HovercraftParams*>(nullptr)));
  if (model == "wheeled") add(IdentifiedFields(static_cast<const WheeledParams*>(nullptr)));
  if (model == "motor") add(IdentifiedFields(static_cast<const MotorParams*>(nullptr)));
  return names;
}

const ParamFields<WheeledParams>& IdentifiedFields(const WheeledParams*) {
  static const ParamFields<WheeledParams> f = {
      {"a1_left", &WheeledParams::a1_left},   {"a2_left", &WheeledParams::a2_left},
      {"a3_left", &WheeledParams::a3_left},   {"a1_right", &WheeledParams::a1_right},
      {"a2_right", &WheeledParams::a2_right}, {"a3_right", &WheeledParams::a3_right}};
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
  static constexpr bool kHasPosition = false;
  static constexpr PositionIndex kPos{MotorModel::kPhi, MotorModel::kPhi};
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
