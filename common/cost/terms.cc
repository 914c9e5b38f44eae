#include "common/cost/terms.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace drhc {
namespace {

double WrapAngle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

std::vector<int> Nonzero(const Eigen::VectorXd& w) {
  std::vector<int> idx;
  for (int i = 0; i < w.size(); ++i) {
    if (w[i] < 0.0) throw std::invalid_argument("cost weights must be >= 0");
    if (w[i] > 0.0) idx.push_back(i);
  }
  return idx;
}

// √(weight·dt) for integral stages, √weight for the terminal.
double Scale(const Stage& s, double weight) {
  return std::sqrt(s.terminal ? weight : weight * s.dt_s);
}

}  // namespace

TrackingTerm::TrackingTerm(std::string name, Eigen::VectorXd stage_weights,
                           Eigen::VectorXd terminal_weights)
    : CostTerm(std::move(name)),
      q_(std::move(stage_weights)),
      r_(std::move(terminal_weights)),
      stage_idx_(Nonzero(q_)),
      terminal_idx_(Nonzero(r_)) {}

// The setters copy into the term's own vectors: same sizes every step, so
// the copies reuse their storage.
void TrackingTerm::SetReference(const std::vector<Eigen::VectorXd>& reference,
                                const Eigen::VectorXd& terminal_reference) {
  reference_ = reference;
  terminal_reference_ = terminal_reference;
}

void TrackingTerm::Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r,
                            Eigen::Ref<Eigen::MatrixXd> dr_dx,
                            Eigen::Ref<Eigen::MatrixXd> /*dr_du*/,
                            Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const {
  const auto& idx = s.terminal ? terminal_idx_ : stage_idx_;
  const Eigen::VectorXd& w = s.terminal ? r_ : q_;
  const Eigen::VectorXd& ref = s.terminal ? terminal_reference_ : reference_[s.k];
  for (size_t row = 0; row < idx.size(); ++row) {
    const int i = idx[row];
    const double scale = Scale(s, w[i]);
    r[row] = scale * ((*s.x)[i] - ref[i]);
    dr_dx(row, i) = scale;
  }
}

DesiredAngleTerm::DesiredAngleTerm(std::string name, DesiredAngleMode mode, double stage_weight,
                                   double terminal_weight, PositionIndex pos, int theta_index,
                                   double lateral_scale_m)
    : CostTerm(std::move(name)),
      mode_(mode),
      stage_weight_(stage_weight),
      terminal_weight_(terminal_weight),
      pos_(pos),
      theta_(theta_index),
      lateral_scale_m_(lateral_scale_m) {
  if (stage_weight < 0 || terminal_weight < 0 || !(lateral_scale_m > 0)) {
    throw std::invalid_argument("desired angle weights must be >= 0 and the scale > 0");
  }
}

void DesiredAngleTerm::SetReference(const std::vector<Eigen::Vector2d>& reference,
                                    const Eigen::Vector2d& terminal_reference) {
  reference_ = reference;
  terminal_reference_ = terminal_reference;
}

void DesiredAngleTerm::Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r,
                                Eigen::Ref<Eigen::MatrixXd> dr_dx,
                                Eigen::Ref<Eigen::MatrixXd> /*dr_du*/,
                                Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const {
  const double scale = Scale(s, s.terminal ? terminal_weight_ : stage_weight_);
  const Eigen::Vector2d ref = s.terminal ? terminal_reference_ : reference_[s.k];
  const Eigen::VectorXd& x = *s.x;
  const double th = x[theta_];
  switch (mode_) {
    case DesiredAngleMode::kLiteral: {
      // θ_D = atan2(dy, dx) with (dx, dy) = ref − p; ∂θ_D/∂p = (dy, −dx)/d².
      const double dx = ref.x() - x[pos_.x], dy = ref.y() - x[pos_.y];
      const double d2 = dx * dx + dy * dy + 1e-12;
      r[0] = scale * WrapAngle(th - std::atan2(dy, dx));
      dr_dx(0, theta_) = scale;
      dr_dx(0, pos_.x) = -scale * dy / d2;
      dr_dx(0, pos_.y) = scale * dx / d2;
      break;
    }
    case DesiredAngleMode::kFrozen: {
      const Eigen::VectorXd& x0 = *s.x0;
      const double theta_d = std::atan2(ref.y() - x0[pos_.y], ref.x() - x0[pos_.x]);
      r[0] = scale * WrapAngle(th - theta_d);
      dr_dx(0, theta_) = scale;
      break;
    }
    case DesiredAngleMode::kLateral: {
      const double dx = ref.x() - x[pos_.x], dy = ref.y() - x[pos_.y];
      const double c = std::cos(th), sn = std::sin(th);
      const double k = scale / lateral_scale_m_;
      r[0] = k * (c * dy - sn * dx);
      dr_dx(0, theta_) = k * (-sn * dy - c * dx);
      dr_dx(0, pos_.x) = k * sn;
      dr_dx(0, pos_.y) = -k * c;
      break;
    }
  }
}

InputEffortTerm::InputEffortTerm(std::string name, Eigen::VectorXd weights, int first_stage)
    : CostTerm(std::move(name)), c_(std::move(weights)), first_stage_(first_stage) {
  Nonzero(c_);
}

void InputEffortTerm::Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r,
                               Eigen::Ref<Eigen::MatrixXd> /*dr_dx*/,
                               Eigen::Ref<Eigen::MatrixXd> dr_du,
                               Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const {
  if (s.k < first_stage_) return;  // zero rows before the shifted window
  for (int i = 0; i < c_.size(); ++i) {
    const double scale = Scale(s, c_[i]);
    r[i] = scale * (*s.u)[i];
    dr_du(i, i) = scale;
  }
}

InputRateTerm::InputRateTerm(std::string name, Eigen::VectorXd weights)
    : CostTerm(std::move(name)), w_(std::move(weights)) {
  Nonzero(w_);
}

void InputRateTerm::Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r,
                             Eigen::Ref<Eigen::MatrixXd> /*dr_dx*/,
                             Eigen::Ref<Eigen::MatrixXd> dr_du,
                             Eigen::Ref<Eigen::MatrixXd> dr_du_prev) const {
  if (s.terminal || s.u_prev == nullptr) return;
  for (int i = 0; i < w_.size(); ++i) {
    const double scale = std::sqrt(w_[i] * s.dt_s) / s.dt_s;
    r[i] = scale * ((*s.u)[i] - (*s.u_prev)[i]);
    dr_du(i, i) = scale;
    dr_du_prev(i, i) = -scale;
  }
}

FormationTerm::FormationTerm(std::string name, PositionIndex pos, double r_ij_m,
                             double stage_weight, double terminal_weight, int first_stage,
                             double smoothing_m, std::optional<Eigen::Vector2d> offset_m)
    : CostTerm(std::move(name)),
      pos_(pos),
      r_ij_(r_ij_m),
      stage_weight_(stage_weight),
      terminal_weight_(terminal_weight),
      first_stage_(first_stage),
      eps_(smoothing_m),
      offset_(offset_m) {
  if (r_ij_m < 0 || stage_weight < 0 || terminal_weight < 0) {
    throw std::invalid_argument("formation r_ij and weights must be >= 0");
  }
}

void FormationTerm::SetNeighbour(const std::vector<Eigen::Vector2d>& positions,
                                 const Eigen::Vector2d& terminal_position) {
  neighbour_ = positions;
  terminal_neighbour_ = terminal_position;
}

void FormationTerm::Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r,
                             Eigen::Ref<Eigen::MatrixXd> dr_dx,
                             Eigen::Ref<Eigen::MatrixXd> /*dr_du*/,
                             Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const {
  if (!active_ || (!s.terminal && s.k < first_stage_)) return;
  const double scale = Scale(s, s.terminal ? terminal_weight_ : stage_weight_);
  const Eigen::Vector2d pj = s.terminal ? terminal_neighbour_ : neighbour_[s.k];
  const Eigen::Vector2d e((*s.x)[pos_.x] - pj.x(), (*s.x)[pos_.y] - pj.y());
  if (offset_) {  // the displacement form: r = √w (p_i − p_j − d_ij)
    r.head<2>() = scale * (e - *offset_);
    dr_dx(0, pos_.x) = scale;
    dr_dx(1, pos_.y) = scale;
    return;
  }
  const double d = std::sqrt(e.squaredNorm() + eps_ * eps_);
  r[0] = scale * (d - r_ij_);
  dr_dx(0, pos_.x) = scale * e.x() / d;
  dr_dx(0, pos_.y) = scale * e.y() / d;
}

HeadingAlignmentTerm::HeadingAlignmentTerm(std::string name, int theta_index, double weight,
                                           int first_stage)
    : CostTerm(std::move(name)), theta_(theta_index), weight_(weight), first_stage_(first_stage) {
  if (!(weight >= 0)) throw std::invalid_argument("heading alignment weight must be >= 0");
}

void HeadingAlignmentTerm::SetNeighbourVelocity(const std::vector<Eigen::Vector2d>& velocities) {
  velocity_ = velocities;
}

void HeadingAlignmentTerm::Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r,
                                    Eigen::Ref<Eigen::MatrixXd> dr_dx,
                                    Eigen::Ref<Eigen::MatrixXd> /*dr_du*/,
                                    Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const {
  if (!active_ || s.terminal || s.k < first_stage_) return;
  const double scale = Scale(s, weight_);
  const Eigen::Vector2d& v = velocity_[s.k];
  const double th = (*s.x)[theta_], c = std::cos(th), sn = std::sin(th);
  r[0] = scale * (c * v.y() - sn * v.x());
  dr_dx(0, theta_) = scale * (-sn * v.y() - c * v.x());
}

FacingTerm::FacingTerm(std::string name, PositionIndex pos, int theta_index, double weight,
                       std::vector<double> r_ij_m)
    : CostTerm(std::move(name)),
      pos_(pos),
      theta_(theta_index),
      weight_(weight),
      r_ij_(std::move(r_ij_m)) {
  if (!(weight >= 0)) throw std::invalid_argument("facing weight must be >= 0");
}

void FacingTerm::SetNeighbours(const std::vector<Eigen::Vector2d>& positions,
                               const std::vector<bool>& active) {
  if (positions.size() != r_ij_.size() || active.size() != r_ij_.size()) {
    throw std::invalid_argument("facing term: one position and flag per formation edge");
  }
  neighbour_ = positions;
  active_ = active;
}

namespace {

// The facing terms' residual scale·sin((θ − ψ)/2) (zero facing ψ, largest
// facing away, whatever θ's winding) and its derivative in θ.
void FaceResidual(double scale, double theta, double psi, int theta_index,
                  Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::MatrixXd> dr_dx) {
  const double delta = std::remainder(theta - psi, 2.0 * std::numbers::pi);
  r[0] = scale * std::sin(0.5 * delta);
  dr_dx(0, theta_index) = scale * 0.5 * std::cos(0.5 * delta);
}

}  // namespace

PathTrackingTerm::PathTrackingTerm(std::string name, PositionIndex pos, std::vector<Disk> obstacles,
                                   double stage_weight, double terminal_weight)
    : CostTerm(std::move(name)),
      pos_(pos),
      obstacles_(std::move(obstacles)),
      stage_weight_(stage_weight),
      terminal_weight_(terminal_weight) {}

void PathTrackingTerm::SetReference(const std::vector<Eigen::Vector2d>& reference,
                                    const Eigen::Vector2d& terminal_reference) {
  reference_.assign(reference.begin(), reference.end());
  terminal_reference_ = terminal_reference;
}

void PathTrackingTerm::Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r,
                                Eigen::Ref<Eigen::MatrixXd> dr_dx,
                                Eigen::Ref<Eigen::MatrixXd> /*dr_du*/,
                                Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const {
  const double w = s.terminal ? terminal_weight_ : stage_weight_ * s.dt_s;
  if (w <= 0) return;
  const Eigen::Vector2d& goal =
      s.terminal ? terminal_reference_ : reference_.at(static_cast<std::size_t>(s.k));
  const Eigen::Vector2d p((*s.x)[pos_.x], (*s.x)[pos_.y]);
  const PathAround path = PathLength(p, goal, obstacles_);
  const double scale = std::sqrt(w);
  const Eigen::Vector2d& u = path.gradient;
  r.head<2>() = scale * path.length_m * u;
  Eigen::Matrix2d J = Eigen::Matrix2d::Identity();
  if (path.around) {
    const double leg = (p - path.waypoint).norm();
    const Eigen::Matrix2d uu = u * u.transpose();
    J = uu + (leg > 1e-9 ? path.length_m / leg : 1.0) * (Eigen::Matrix2d::Identity() - uu);
  }
  J *= scale;
  dr_dx(0, pos_.x) = J(0, 0);
  dr_dx(0, pos_.y) = J(0, 1);
  dr_dx(1, pos_.x) = J(1, 0);
  dr_dx(1, pos_.y) = J(1, 1);
}

PathFacingTerm::PathFacingTerm(std::string name, PositionIndex pos, int theta_index,
                               std::vector<Disk> obstacles, double weight)
    : CostTerm(std::move(name)),
      pos_(pos),
      theta_(theta_index),
      obstacles_(std::move(obstacles)),
      weight_(weight) {}

void PathFacingTerm::Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r,
                              Eigen::Ref<Eigen::MatrixXd> dr_dx,
                              Eigen::Ref<Eigen::MatrixXd> /*dr_du*/,
                              Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const {
  if (!s.terminal || s.x0 == nullptr) return;
  const Eigen::Vector2d p0((*s.x0)[pos_.x], (*s.x0)[pos_.y]);
  const Eigen::Vector2d leg = PathLength(p0, terminal_reference_, obstacles_).waypoint - p0;
  const double mag = leg.norm();
  if (mag < 1e-12) return;
  FaceResidual(std::sqrt(weight_) * mag, (*s.x)[theta_], std::atan2(leg.y(), leg.x()), theta_,
               r, dr_dx);
}

void FacingTerm::Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r,
                          Eigen::Ref<Eigen::MatrixXd> dr_dx, Eigen::Ref<Eigen::MatrixXd> /*dr_du*/,
                          Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const {
  if (!s.terminal || s.x0 == nullptr) return;
  const Eigen::Vector2d p0((*s.x0)[pos_.x], (*s.x0)[pos_.y]);
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  for (std::size_t j = 0; j < neighbour_.size(); ++j) {
    if (!active_[j]) continue;
    const Eigen::Vector2d d = p0 - neighbour_[j];
    const double n = d.norm();
    if (n > 1e-9) g += (n - r_ij_[j]) * d / n;
  }
  const double mag = g.norm();
  if (mag < 1e-12) return;
  FaceResidual(std::sqrt(weight_) * mag, (*s.x)[theta_], std::atan2(-g.y(), -g.x()), theta_, r,
               dr_dx);
}

SeparationTerm::SeparationTerm(std::string name, PositionIndex pos, int slots, double safety_m,
                               double weight, SeparationForm form, double horizon_s,
                               double activation, double smoothing_m)
    : CostTerm(std::move(name)),
      pos_(pos),
      form_(form),
      horizon_s_(horizon_s),
      activation_m_(activation * safety_m),
      weight_(weight),
      eps_(smoothing_m),
      others_(static_cast<std::size_t>(std::max(0, slots))) {
  if (!(safety_m > 0) || !(weight >= 0) || !(activation >= 1) || slots < 1) {
    throw std::invalid_argument("separation term: need safety > 0, weight >= 0, activation >= 1, "
                                "slots >= 1");
  }
}

void SeparationTerm::SetOthers(const std::vector<std::vector<Eigen::Vector2d>>& others) {
  if (others.size() != others_.size()) {
    throw std::invalid_argument("separation term: " + std::to_string(others.size()) +
                                " vehicles for " + std::to_string(others_.size()) + " slots");
  }
  for (std::size_t k = 0; k < others.size(); ++k) others_[k].assign(others[k].begin(), others[k].end());
}

void SeparationTerm::SetSelf(const std::vector<Eigen::Vector2d>& self,
                             const std::vector<bool>& first) {
  if (first.size() > others_.size()) {
    throw std::invalid_argument("separation term: " + std::to_string(first.size()) +
                                " sides for " + std::to_string(others_.size()) + " slots");
  }
  self_.assign(self.begin(), self.end());
  first_.assign(first.begin(), first.end());
}

void SeparationTerm::Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r,
                              Eigen::Ref<Eigen::MatrixXd> dr_dx,
                              Eigen::Ref<Eigen::MatrixXd> /*dr_du*/,
                              Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const {
  if (s.terminal) return;
  if (horizon_s_ > 0 && s.k * s.dt_s > horizon_s_ + 1e-9) return;  // beyond its horizon
  const double scale = Scale(s, weight_);
  const Eigen::Vector2d p((*s.x)[pos_.x], (*s.x)[pos_.y]);
  for (std::size_t k = 0; k < others_.size(); ++k) {
    const std::vector<Eigen::Vector2d>& q = others_[k];
    if (q.size() <= static_cast<std::size_t>(s.k)) continue;  // an empty slot
    const auto row = static_cast<Eigen::Index>(k);
    // Without its own last plan (none given) the half-plane form keeps the
    // whole distance, as the distance form does.
    if (form_ == SeparationForm::kHalfPlane && self_.size() > static_cast<std::size_t>(s.k)) {
      const double keep = 0.5 * activation_m_;
      const Eigen::Vector2d& own = self_[s.k];
      const Eigen::Vector2d gap = own - q[s.k];
      const double len = gap.norm();
      const bool first = k < first_.size() && first_[k];
      const Eigen::Vector2d n =
          len > 1e-6 ? Eigen::Vector2d(gap / len) : Eigen::Vector2d(first ? -1.0 : 1.0, 0.0);
      const double side = n.dot(p - 0.5 * (own + q[s.k]));  // m on this vehicle's side
      if (side >= keep) continue;
      r[row] = scale * (keep - side);
      dr_dx(row, pos_.x) = -scale * n.x();
      dr_dx(row, pos_.y) = -scale * n.y();
      continue;
    }
    const Eigen::Vector2d e = p - q[s.k];
    const double d = std::sqrt(e.squaredNorm() + eps_ * eps_);
    if (d >= activation_m_) continue;
    r[row] = scale * (activation_m_ - d);
    dr_dx(row, pos_.x) = -scale * e.x() / d;
    dr_dx(row, pos_.y) = -scale * e.y() / d;
  }
}

ObstacleTerm::ObstacleTerm(std::string name, PositionIndex pos, Eigen::Vector2d center,
                           double radius_m, double weight, double barrier_switch_m)
    : CostTerm(std::move(name)),
      pos_(pos),
      center_(center),
      radius_(radius_m),
      weight_(weight),
      s0_(barrier_switch_m) {
  if (!(radius_m > 0) || weight < 0 || !(barrier_switch_m > 0)) {
    throw std::invalid_argument("obstacle needs radius > 0, weight >= 0, switch > 0");
  }
}

void ObstacleTerm::Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r,
                            Eigen::Ref<Eigen::MatrixXd> dr_dx,
                            Eigen::Ref<Eigen::MatrixXd> /*dr_du*/,
                            Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const {
  const double scale = Scale(s, weight_);
  const Eigen::Vector2d e((*s.x)[pos_.x] - center_.x(), (*s.x)[pos_.y] - center_.y());
  const double d = std::sqrt(e.squaredNorm() + 1e-12);
  const double clearance = d - radius_;
  double phi, dphi;
  if (clearance >= s0_) {
    phi = 1.0 / clearance;
    dphi = -1.0 / (clearance * clearance);
  } else {  // tangent continuation: keeps growing inside the obstacle
    phi = 2.0 / s0_ - clearance / (s0_ * s0_);
    dphi = -1.0 / (s0_ * s0_);
  }
  r[0] = scale * phi;
  dr_dx(0, pos_.x) = scale * dphi * e.x() / d;
  dr_dx(0, pos_.y) = scale * dphi * e.y() / d;
}

}  // namespace drhc
