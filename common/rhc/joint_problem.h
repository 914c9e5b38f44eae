// The centralized RHC problem of a fleet: every vehicle's inputs as
// variables, the cost the sum of every vehicle's own cost. A vehicle's terms
// that involve only itself (tracking, desired angle, effort, rate, obstacles)
// are its RhcProblem's; each formation edge (57) couples two trajectories, so
// it is a pair term here with its Jacobian towards both vehicles' variables:
//   ∫ P (‖p_i − p_j‖_ε − r_ij)² dτ + K (‖p_i(t+T) − p_j(t or t+T)‖_ε − r_ij)²
// with the stage window of (88) (first_stage) and ‖·‖_ε = √(‖·‖² + ε²), as
// FormationTerm. Variables: p = [p_1; …; p_V], each member's block in order.
#pragma once

#include <optional>
#include <vector>

#include "common/rhc/problem.h"

namespace drhc {

struct JointEdge {
  int i = 0, j = 0;  // member indices: the vehicle whose cost has the edge, its neighbour
  double r_ij_m = 0.1;
  double stage_weight = 1.0, terminal_weight = 1.0;  // P and K of (57)
  int first_stage = 1;                               // (88)'s shifted window
  bool terminal_at_end = false;  // compare p_i(t+T) with p_j(t+T), not p_j(t)
  // The angle example's (33) instead of a distance: the signed residual
  // p_i − p_j + r_ij on the position's first coordinate (θ of the angle
  // model), so that θ_i settles at θ_j − θ_ij.
  bool difference = false;
  // The displacement form (FormationTerm): the vector p_i − p_j − d_ij, two
  // rows a sample, instead of the distance error.
  std::optional<Eigen::Vector2d> offset = std::nullopt;
};

class JointRhcProblem : public LeastSquaresNlp {
 public:
  // Members (shooting problems without constraints) and the edges must
  // outlive the problem; every member has the same horizon.
  JointRhcProblem(std::vector<const RhcProblem*> members, std::vector<JointEdge> edges,
                  PositionIndex pos, double smoothing_m = 1e-3);

  int num_members() const { return static_cast<int>(members_.size()); }
  // Where member m's variables start in p, and how many it has.
  int offset(int m) const { return offsets_[m]; }
  int size(int m) const { return members_[m]->num_variables(); }
  // Edge e's error between the states xi and xj (positions at pos):
  // ‖p_i − p_j‖_ε − r_ij (with norm: ‖p_i − p_j‖_ε there), or p_i − p_j +
  // r_ij for a difference edge. Its rows are this error scaled. For a
  // displacement edge it is ‖p_i − p_j − d_ij‖, whose rows are the vector's.
  static double EdgeError(const JointEdge& e, const Eigen::VectorXd& xi,
                          const Eigen::VectorXd& xj, PositionIndex pos, double smoothing_m,
                          double* norm = nullptr);
  int num_edges() const { return static_cast<int>(edges_.size()); }
  const JointEdge& edge(int k) const { return edges_[k]; }
  // Edge k on or off: off, its rows are zero (the structure stays; a node of
  // fleet.mode neighbourhood switches off the edges of a neighbour it does
  // not hear).
  void set_edge_active(int k, bool on) { active_[k] = on; }

  int num_variables() const override { return num_variables_; }
  int num_residuals() const override { return num_residuals_; }
  void VariableBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const override;
  // J is block-sparse and dense-stored: a member's rows are nonzero only in
  // its own columns, an edge's in its two vehicles'. Only those blocks are
  // written; the rest of a J of another size is zeroed, and a J of the right
  // size is taken to hold those zeros already (one this problem filled, or
  // one its owner zeroed: the solvers' buffers are).
  void Residuals(const Eigen::VectorXd& p, Eigen::VectorXd* r,
                 Eigen::MatrixXd* dr_dp) const override;
  // JᵀJ by blocks: a member's rows touch only its own columns, an edge's
  // only its two vehicles'. The dense product costs rows·n² (20 ms an
  // iteration for twelve vehicles); this one rows·(8-16)².
  void NormalMatrix(const Eigen::MatrixXd& J, Eigen::MatrixXd* JtJ) const override;
  void TransposeTimes(const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                      Eigen::VectorXd* out) const override;

 private:
  std::vector<const RhcProblem*> members_;
  std::vector<JointEdge> edges_;
  std::vector<char> active_;  // per edge
  PositionIndex pos_;
  double eps_;
  std::vector<int> offsets_;
  std::vector<int> edge_rows_;  // rows of each edge, in order after every member's
  int num_variables_ = 0, num_residuals_ = 0, num_stages_ = 0;
  // Scratch reused by every evaluation.
  mutable Eigen::VectorXd r_member_;
  mutable Eigen::MatrixXd j_member_;
};

}  // namespace drhc
