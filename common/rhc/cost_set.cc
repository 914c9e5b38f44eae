#include "common/rhc/cost_set.h"

#include <stdexcept>
#include <string>

namespace drhc {

CostTermSet::CostTermSet(const CostConfig& cfg, int nx, int nu, PositionIndex pos, int theta_index)
    : pos_(pos), formation_terminal_at_end_(cfg.formation_terminal_at_end) {
  if (cfg.tracking_q.size() > 0 || cfg.tracking_r.size() > 0) {
    if (cfg.tracking_q.size() != nx || cfg.tracking_r.size() != nx) {
      throw std::invalid_argument("tracking weights need " + std::to_string(nx) +
                                  " entries (Q and R)");
    }
    Eigen::VectorXd q = cfg.tracking_q, r = cfg.tracking_r;
    if (cfg.path_around_obstacles) {
      // The position part goes round the obstacles: one weight for x and y.
      if (q[pos.x] != q[pos.y] || r[pos.x] != r[pos.y]) {
        throw std::invalid_argument(
            "path_around_obstacles measures distance, not x and y apart: Q and R need equal x "
            "and y weights");
      }
      std::vector<Disk> disks;
      for (const ObstacleConfig& o : cfg.obstacles) disks.push_back({o.center_m, o.radius_m + cfg.path_margin_m});
      path_ = std::make_unique<PathTrackingTerm>("path_tracking", pos, disks, q[pos.x], r[pos.x]);
      views_.push_back(path_.get());
      if (cfg.path_facing_weight > 0) {
        path_facing_ = std::make_unique<PathFacingTerm>("path_facing", pos, theta_index, disks,
                                                        cfg.path_facing_weight);
        views_.push_back(path_facing_.get());
      }
      q[pos.x] = q[pos.y] = r[pos.x] = r[pos.y] = 0.0;
    }
    if ((q.array() != 0).any() || (r.array() != 0).any()) {  // anything left besides position
      tracking_ = std::make_unique<TrackingTerm>("tracking", q, r);
      views_.push_back(tracking_.get());
    }
  }
  if (cfg.angle_weight > 0.0 || cfg.angle_terminal_weight > 0.0) {
    angle_ = std::make_unique<DesiredAngleTerm>("desired_angle", cfg.angle_mode, cfg.angle_weight,
                                                cfg.angle_terminal_weight, pos, theta_index,
                                                cfg.lateral_scale_m);
    views_.push_back(angle_.get());
  }
  if (cfg.effort_c.size() > 0) {
    effort_ = std::make_unique<InputEffortTerm>("input_effort", cfg.effort_c, 1 + cfg.shift_stages);
    views_.push_back(effort_.get());
  }
  if (cfg.input_rate_weight > 0.0) {
    rate_ = std::make_unique<InputRateTerm>("input_rate",
                                            Eigen::VectorXd::Constant(nu, cfg.input_rate_weight));
    views_.push_back(rate_.get());
  }
  for (size_t i = 0; i < cfg.obstacles.size(); ++i) {
    const ObstacleConfig& o = cfg.obstacles[i];
    obstacles_.push_back(std::make_unique<ObstacleTerm>("obstacle_" + std::to_string(i), pos,
                                                        o.center_m, o.radius_m, o.weight));
    views_.push_back(obstacles_.back().get());
  }
  for (size_t i = 0; i < cfg.formation.size(); ++i) {
    const FormationEdgeConfig& e = cfg.formation[i];
    formation_.push_back(std::make_unique<FormationTerm>("formation_" + std::to_string(i), pos,
                                                         e.r_ij_m, e.stage_weight,
                                                         e.terminal_weight, 1 + cfg.shift_stages,
                                                         1e-3, e.offset_m));
    views_.push_back(formation_.back().get());
    if (cfg.heading_weight > 0.0) {
      heading_.push_back(std::make_unique<HeadingAlignmentTerm>(
          "heading_" + std::to_string(i), theta_index, cfg.heading_weight, 1 + cfg.shift_stages));
      views_.push_back(heading_.back().get());
    }
  }
  if (cfg.separation_m > 0.0) {
    separation_ = std::make_unique<SeparationTerm>("separation", pos, cfg.separation_slots,
                                                   cfg.separation_m, cfg.separation_weight,
                                                   cfg.separation_form,
                                                   cfg.separation_horizon_s);
    views_.push_back(separation_.get());
    others_.resize(static_cast<std::size_t>(cfg.separation_slots));
  }
  if (cfg.facing_weight > 0.0 && !cfg.formation.empty()) {
    std::vector<double> r_ij;
    for (const FormationEdgeConfig& e : cfg.formation) r_ij.push_back(e.r_ij_m);
    facing_ = std::make_unique<FacingTerm>("facing", pos, theta_index, cfg.facing_weight,
                                           std::move(r_ij));
    views_.push_back(facing_.get());
  }
}

void CostTermSet::Update(double t0, double dt, int N, const StepContext& ctx) {
  // Every buffer below keeps its size from one step to the next, so a
  // steady-state update allocates nothing.
  if (tracking_ || angle_ || path_) {
    if (!ctx.reference) throw std::invalid_argument("this cost needs a reference trajectory");
    ref_.resize(N + 1);
    for (int k = 0; k <= N; ++k) ref_[k] = ctx.reference(t0 + k * dt);
    terminal_ = ctx.terminal_reference ? *ctx.terminal_reference : ref_[N];
    if (tracking_) tracking_->SetReference(ref_, terminal_);
    if (angle_ || path_) {  // the terms that see the reference's position only
      ref_positions_.resize(N + 1);
      for (int k = 0; k <= N; ++k) ref_positions_[k] = Eigen::Vector2d(ref_[k][pos_.x], ref_[k][pos_.y]);
      const Eigen::Vector2d end(terminal_[pos_.x], terminal_[pos_.y]);
      if (angle_) angle_->SetReference(ref_positions_, end);
      if (path_) path_->SetReference(ref_positions_, end);
      if (path_facing_) path_facing_->SetTerminalReference(end);
    }
  }
  if (ctx.neighbours.size() != formation_.size()) {
    throw std::invalid_argument("step has " + std::to_string(ctx.neighbours.size()) +
                                " neighbour predictions for " + std::to_string(formation_.size()) +
                                " formation edges");
  }
  at_end_.clear();  // for the facing term, if any
  active_edges_.clear();
  for (size_t i = 0; i < formation_.size(); ++i) {
    const bool active = ctx.neighbour_active.empty() || ctx.neighbour_active[i];
    formation_[i]->set_active(active);
    positions_.resize(N + 1);
    for (int k = 0; k <= N; ++k) positions_[k] = ctx.neighbours[i](t0 + k * dt);
    if (facing_) {
      at_end_.push_back(positions_[N]);
      active_edges_.push_back(active);
    }
    // (57)'s terminal term compares with the neighbour at t (the start), or
    // with its prediction at t + T.
    const Eigen::Vector2d terminal = formation_terminal_at_end_ ? positions_[N] : positions_[0];
    if (!heading_.empty()) {
      // The neighbour's predicted velocity, by central differences of its
      // predicted positions (one sample apart).
      velocities_.resize(N + 1);
      for (int k = 0; k <= N; ++k) {
        const double t = t0 + k * dt;
        velocities_[k] = (ctx.neighbours[i](t + 0.5 * dt) - ctx.neighbours[i](t - 0.5 * dt)) / dt;
      }
      heading_[i]->set_active(active);
      heading_[i]->SetNeighbourVelocity(velocities_);
    }
    formation_[i]->SetNeighbour(positions_, terminal);
  }
  if (facing_) facing_->SetNeighbours(at_end_, active_edges_);
  if (separation_) {
    for (std::size_t k = 0; k < others_.size(); ++k) {
      if (k >= ctx.others.size()) {
        others_[k].clear();
        continue;
      }
      others_[k].resize(N + 1);
      for (int j = 0; j <= N; ++j) others_[k][j] = ctx.others[k](t0 + j * dt);
    }
    separation_->SetOthers(others_);
    if (separation_->form() == SeparationForm::kHalfPlane) {
      self_.clear();
      if (ctx.self_last_plan) {
        self_.resize(N + 1);
        for (int j = 0; j <= N; ++j) self_[j] = ctx.self_last_plan(t0 + j * dt);
      }
      separation_->SetSelf(self_, ctx.others_first);
    }
  }
}

}  // namespace drhc
