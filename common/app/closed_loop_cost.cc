#include "common/app/closed_loop_cost.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/models/kind.h"
#include "common/rhc/controller.h"

namespace drhc {
namespace {

// The kind of a term by its name: "formation_2" is a formation term.
std::string KindOf(const std::string& name) {
  const auto cut = name.find_last_of('_');
  if (cut != std::string::npos && cut + 1 < name.size() &&
      std::all_of(name.begin() + static_cast<long>(cut) + 1, name.end(),
                  [](char c) { return c >= '0' && c <= '9'; })) {
    return name.substr(0, cut);
  }
  return name;
}

bool BeyondThesis(const std::string& kind) {
  return kind == "input_rate" || kind == "heading" || kind == "facing";
}

// The true position of a vehicle at t (linear between rows; held outside).
Eigen::Vector2d PositionAt(const std::vector<TruthRow>& rows, PositionIndex pos, double t_s) {
  const std::int64_t t_us = std::llround(t_s * 1e6);
  auto it = std::lower_bound(rows.begin(), rows.end(), t_us,
                             [](const TruthRow& r, std::int64_t t) { return r.t_us < t; });
  if (it == rows.end()) it = std::prev(rows.end());
  if (it == rows.begin() || it->t_us == t_us) return {it->x[pos.x], it->x[pos.y]};
  const TruthRow& b = *it;
  const TruthRow& a = *std::prev(it);
  const double s = static_cast<double>(t_us - a.t_us) / static_cast<double>(b.t_us - a.t_us);
  return {a.x[pos.x] + s * (b.x[pos.x] - a.x[pos.x]), a.x[pos.y] + s * (b.x[pos.y] - a.x[pos.y])};
}

template <class Model>
void AddVehicle(const FleetVehicle& v,
                const std::map<int, std::vector<TruthRow>>& truth, ClosedLoopCost* out) {
  static constexpr PositionIndex kPos = ModelLayout<Model>::kPos;  // static: lambdas read it (clang)
  const auto mine = truth.find(v.id);
  if (mine == truth.end() || mine->second.size() < 2) return;
  CostConfig cost = v.controller.cost;
  cost.shift_stages = 0;  // (88)'s window belongs to a horizon with a σ offset
  CostTermSet terms(cost, Model::kNx, Model::kNu, kPos, ModelLayout<Model>::kTheta);
  StepContext ctx;
  if (v.reference) {
    ctx.reference = PositionStateReference(MakeReference(*v.reference), Model::kNx, kPos.x, kPos.y);
  }
  for (const FormationEdge& e : v.neighbours) {
    const auto n = truth.find(e.neighbour);
    if (n == truth.end() || n->second.empty()) return;  // nothing to compare with
    const std::vector<TruthRow>* rows = &n->second;
    if constexpr (std::is_same_v<Model, AngleModel>) {
      // (33): an angle follower tracks its neighbour's angle minus θ_ij.
      ctx.reference = [rows, r = e.r_ij_m](double t) {
        return ReferenceState(Eigen::Vector2d(0.0, PositionAt(*rows, kPos, t).x() - r));
      };
      break;
    } else {
      ctx.neighbours.push_back([rows](double t) { return PositionAt(*rows, kPos, t); });
    }
  }
  const std::vector<TruthRow>& rows = mine->second;
  const Eigen::VectorXd* u_prev = nullptr;
  Eigen::VectorXd r;
  Eigen::MatrixXd dx, du, dup;
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    const TruthRow& row = rows[k];
    const double t = row.t_us * 1e-6;
    if (t < out->from_s - 1e-9 || t > out->to_s + 1e-9) {
      u_prev = nullptr;
      continue;
    }
    const double dt = (rows[k + 1].t_us - row.t_us) * 1e-6;
    if (dt <= 0) continue;
    // Update fills sample k = 1 of a one-stage horizon starting dt before t.
    terms.Update(t - dt, dt, 1, ctx);
    Stage s;
    s.k = 1;
    s.t_s = t;
    s.dt_s = dt;
    s.x = &row.x;
    s.u = &row.u;
    s.u_prev = u_prev;
    s.x0 = &row.x;
    for (const CostTerm* term : terms.terms()) {
      const int n = term->stage_rows();
      if (n == 0 || (term->uses_previous_input() && u_prev == nullptr)) continue;
      r.setZero(n);
      dx.setZero(n, Model::kNx);
      du.setZero(n, Model::kNu);
      dup.setZero(n, Model::kNu);
      term->Evaluate(s, r, dx, du, dup);
      const std::string kind = KindOf(term->name());
      const double c = r.squaredNorm();
      out->by_term[kind] += c;
      if (BeyondThesis(kind)) {
        out->beyond_thesis += c;
      } else {
        out->total += c;
        out->by_vehicle[v.id] += c;
      }
    }
    u_prev = &row.u;
  }
}

}  // namespace

ClosedLoopCost EvaluateClosedLoopCost(const Scenario& sc,
                                      const std::map<int, std::vector<TruthRow>>& truth,
                                      double from_s, double to_s) {
  ClosedLoopCost out;
  out.from_s = from_s;
  out.to_s = to_s;
  for (const FleetVehicle& v : sc.vehicles) {
    if (v.role == Role::kOpenLoop) continue;
    out.by_vehicle[v.id] = 0.0;
    VisitNodeModel(v.model,
                   [&]<class M>(std::type_identity<M>) { AddVehicle<M>(v, truth, &out); });
  }
  return out;
}

std::map<int, std::vector<TruthRow>> ReadPlantLog(const Scenario& sc, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the plant log");
  std::map<int, std::pair<int, int>> sizes;  // vehicle → (n_x, n_u)
  for (const VehicleConfig& v : sc.testbed.plant.vehicles) {
    sizes[v.id] = {Facts(v.model).nx, Facts(v.model).nu};
  }
  std::map<int, std::vector<TruthRow>> out;
  std::string line;
  std::getline(in, line);  // the header
  for (int n = 2; std::getline(in, line); ++n) {
    // t_us,vehicle,s0..s5,u0,u1,synced,failsafe: empty cells past a model's sizes.
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    const auto bad = [&](const std::string& what) {
      return std::runtime_error(path + ":" + std::to_string(n) + ": " + what + ": '" + line + "'");
    };
    if (cells.size() < 10) throw bad("expected 12 columns");
    try {
      const int id = std::stoi(cells[1]);
      const auto size = sizes.find(id);
      if (size == sizes.end()) throw bad("vehicle " + cells[1] + " is not a plant vehicle");
      TruthRow row;
      row.t_us = std::stoll(cells[0]);
      row.x.resize(size->second.first);
      row.u.resize(size->second.second);
      for (int i = 0; i < row.x.size(); ++i) row.x[i] = std::stod(cells[2 + i]);
      for (int i = 0; i < row.u.size(); ++i) row.u[i] = std::stod(cells[8 + i]);
      out[id].push_back(std::move(row));
    } catch (const std::logic_error&) {  // stoi/stod: not a number
      throw bad("not a number");
    }
  }
  return out;
}

}  // namespace drhc
