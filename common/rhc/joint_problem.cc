#include "common/rhc/joint_problem.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace drhc {
namespace {

// Rows an edge writes: one per stage of its window, and one terminal (two
// each for a displacement edge).
int EdgeRows(const JointEdge& e, int num_stages) {
  const int samples =
      (e.stage_weight > 0 ? num_stages - e.first_stage + 1 : 0) + (e.terminal_weight > 0 ? 1 : 0);
  return e.offset ? 2 * samples : samples;
}

}  // namespace

double JointRhcProblem::EdgeError(const JointEdge& e, const Eigen::VectorXd& xi,
                                  const Eigen::VectorXd& xj, PositionIndex pos,
                                  double smoothing_m, double* norm) {
  if (e.difference) return xi[pos.x] - xj[pos.x] + e.r_ij_m;
  const Eigen::Vector2d d(xi[pos.x] - xj[pos.x], xi[pos.y] - xj[pos.y]);
  if (e.offset) return (d - *e.offset).norm();
  const double n = std::sqrt(d.squaredNorm() + smoothing_m * smoothing_m);
  if (norm) *norm = n;
  return n - e.r_ij_m;
}

JointRhcProblem::JointRhcProblem(std::vector<const RhcProblem*> members,
                                 std::vector<JointEdge> edges, PositionIndex pos,
                                 double smoothing_m)
    : members_(std::move(members)), edges_(std::move(edges)), pos_(pos), eps_(smoothing_m) {
  if (members_.empty()) throw std::invalid_argument("joint problem: no members");
  num_stages_ = members_.front()->parameterization().num_stages();
  for (const RhcProblem* m : members_) {
    if (m->num_constraints() != 0) {
      throw std::invalid_argument(
          "joint problem: a member has general constraints (the flat wheeled form); "
          "the centralized controller needs the input-spline form");
    }
    if (m->parameterization().num_stages() != num_stages_) {
      throw std::invalid_argument("joint problem: members' horizons differ");
    }
    offsets_.push_back(num_variables_);
    num_variables_ += m->num_variables();
    num_residuals_ += m->num_residuals();
  }
  for (const JointEdge& e : edges_) {
    if (e.i < 0 || e.j < 0 || e.i >= num_members() || e.j >= num_members() || e.i == e.j ||
        e.first_stage < 1 || e.first_stage > num_stages_) {
      throw std::invalid_argument("joint problem: edge " + std::to_string(e.i) + "-" +
                                  std::to_string(e.j) + " is not between two members");
    }
    edge_rows_.push_back(EdgeRows(e, num_stages_));
    num_residuals_ += edge_rows_.back();
  }
  active_.assign(edges_.size(), 1);
}

void JointRhcProblem::TransposeTimes(const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                                     Eigen::VectorXd* out) const {
  out->setZero(num_variables_);
  int row = 0;
  for (int m = 0; m < num_members(); ++m) {
    const int n = members_[m]->num_residuals();
    out->segment(offsets_[m], size(m)).noalias() +=
        J.block(row, offsets_[m], n, size(m)).transpose() * r.segment(row, n);
    row += n;
  }
  for (std::size_t k = 0; k < edges_.size(); ++k) {
    const JointEdge& e = edges_[k];
    const int n = edge_rows_[k];
    for (const int v : {e.i, e.j}) {
      out->segment(offsets_[v], size(v)).noalias() +=
          J.block(row, offsets_[v], n, size(v)).transpose() * r.segment(row, n);
    }
    row += n;
  }
}

void JointRhcProblem::NormalMatrix(const Eigen::MatrixXd& J, Eigen::MatrixXd* JtJ) const {
  JtJ->setZero(num_variables_, num_variables_);
  int row = 0;
  for (int m = 0; m < num_members(); ++m) {
    const int n = members_[m]->num_residuals();
    const auto Jm = J.block(row, offsets_[m], n, size(m));
    JtJ->block(offsets_[m], offsets_[m], size(m), size(m)).noalias() += Jm.transpose() * Jm;
    row += n;
  }
  for (std::size_t k = 0; k < edges_.size(); ++k) {
    const JointEdge& e = edges_[k];
    const int n = edge_rows_[k];
    const auto Ji = J.block(row, offsets_[e.i], n, size(e.i));
    const auto Jj = J.block(row, offsets_[e.j], n, size(e.j));
    JtJ->block(offsets_[e.i], offsets_[e.i], size(e.i), size(e.i)).noalias() += Ji.transpose() * Ji;
    JtJ->block(offsets_[e.j], offsets_[e.j], size(e.j), size(e.j)).noalias() += Jj.transpose() * Jj;
    JtJ->block(offsets_[e.i], offsets_[e.j], size(e.i), size(e.j)).noalias() += Ji.transpose() * Jj;
    JtJ->block(offsets_[e.j], offsets_[e.i], size(e.j), size(e.i)).noalias() += Jj.transpose() * Ji;
    row += n;
  }
}

void JointRhcProblem::VariableBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const {
  lo->resize(num_variables_);
  hi->resize(num_variables_);
  Eigen::VectorXd l, h;
  for (int m = 0; m < num_members(); ++m) {
    members_[m]->VariableBounds(&l, &h);
    lo->segment(offsets_[m], size(m)) = l;
    hi->segment(offsets_[m], size(m)) = h;
  }
}

void JointRhcProblem::Residuals(const Eigen::VectorXd& p, Eigen::VectorXd* r,
                                Eigen::MatrixXd* dr_dp) const {
  const bool jac = dr_dp != nullptr;
  r->resize(num_residuals_);
  // Only the blocks are written, every call; J's other entries are zero once
  // and stay so (see the header). Zeroing all of J every call was a quarter
  // of a 24-vehicle joint solve.
  if (jac && (dr_dp->rows() != num_residuals_ || dr_dp->cols() != num_variables_)) {
    dr_dp->setZero(num_residuals_, num_variables_);
  }
  int row = 0;
  // Each member's own terms: its rows, its block of columns. Evaluating them
  // also leaves each member's trajectory in its samples() for the edges.
  for (int m = 0; m < num_members(); ++m) {
    const RhcProblem& mp = *members_[m];
    mp.Residuals(p.segment(offsets_[m], size(m)), &r_member_, jac ? &j_member_ : nullptr);
    const int n = mp.num_residuals();
    r->segment(row, n) = r_member_;
    if (jac) dr_dp->block(row, offsets_[m], n, size(m)) = j_member_;
    row += n;
  }
  const int N = num_stages_;
  for (std::size_t k = 0; k < edges_.size(); ++k) {
    const JointEdge& e = edges_[k];
    if (!active_[k]) {  // zero rows, and zero Jacobian blocks (J keeps what it had)
      const int n = edge_rows_[k];
      r->segment(row, n).setZero();
      if (jac) {
        dr_dp->block(row, offsets_[e.i], n, size(e.i)).setZero();
        dr_dp->block(row, offsets_[e.j], n, size(e.j)).setZero();
      }
      row += n;
      continue;
    }
    const TrajectorySamples& si = members_[e.i]->samples();
    const TrajectorySamples& sj = members_[e.j]->samples();
    const auto pair_row = [&](int ki, int kj, double scale) {
      const Eigen::VectorXd& xi = si.x[ki];
      const Eigen::VectorXd& xj = sj.x[kj];
      if (e.offset) {  // two rows: √w (p_i − p_j − d_ij), each coordinate's
        for (const int c : {pos_.x, pos_.y}) {
          (*r)[row] = scale * (xi[c] - xj[c] - (*e.offset)[c == pos_.x ? 0 : 1]);
          if (jac) {
            dr_dp->block(row, offsets_[e.i], 1, size(e.i)) = scale * si.dx_dp[ki].row(c);
            dr_dp->block(row, offsets_[e.j], 1, size(e.j)) = -scale * sj.dx_dp[kj].row(c);
          }
          ++row;
        }
        return;
      }
      double n = 0.0;  // a distance edge's ‖p_i − p_j‖_ε
      const double error = EdgeError(e, xi, xj, pos_, eps_, &n);
      (*r)[row] = scale * error;
      if (jac) {  // each row's two blocks, written once each
        if (e.difference) {
          dr_dp->block(row, offsets_[e.i], 1, size(e.i)) = scale * si.dx_dp[ki].row(pos_.x);
          dr_dp->block(row, offsets_[e.j], 1, size(e.j)) = -scale * sj.dx_dp[kj].row(pos_.x);
        } else {
          // the norm's gradient, d/‖d‖_ε, on both vehicles' positions
          const double gx = scale * (xi[pos_.x] - xj[pos_.x]) / n;
          const double gy = scale * (xi[pos_.y] - xj[pos_.y]) / n;
          dr_dp->block(row, offsets_[e.i], 1, size(e.i)) =
              gx * si.dx_dp[ki].row(pos_.x) + gy * si.dx_dp[ki].row(pos_.y);
          dr_dp->block(row, offsets_[e.j], 1, size(e.j)) =
              -(gx * sj.dx_dp[kj].row(pos_.x) + gy * sj.dx_dp[kj].row(pos_.y));
        }
      }
      ++row;
    };
    if (e.stage_weight > 0) {
      const double scale = std::sqrt(e.stage_weight * si.dt_s);
      for (int k = e.first_stage; k <= N; ++k) pair_row(k, k, scale);
    }
    if (e.terminal_weight > 0) pair_row(N, e.terminal_at_end ? N : 0, std::sqrt(e.terminal_weight));
  }
}

}  // namespace drhc
