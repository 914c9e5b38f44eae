#include "common/sim/plant.h"

#include <cmath>
#include <stdexcept>

#include "common/models/integrate.h"

namespace drhc {

Plant::Plant(double step_s) : step_s_(step_s) {
  if (!(step_s > 0)) throw std::invalid_argument("plant step must be > 0 s");
}

int Plant::AddVehicle(VehicleModel model, Eigen::VectorXd x0, Actuators actuators) {
  const int nx = std::visit([](const auto& m) { return std::decay_t<decltype(m)>::kNx; }, model);
  const int nu = std::visit([](const auto& m) { return std::decay_t<decltype(m)>::kNu; }, model);
  if (x0.size() != nx) throw std::invalid_argument("initial state has the wrong size");
  vehicles_.push_back({model, std::move(x0), Eigen::VectorXd::Zero(nu), std::move(actuators),
                       Eigen::VectorXd::Zero(nu)});
  return num_vehicles() - 1;
}

void Plant::SetInput(int vehicle, const Eigen::VectorXd& u) {
  PlantVehicle& v = vehicles_.at(vehicle);
  if (u.size() != v.u.size()) throw std::invalid_argument("input has the wrong size");
  std::visit(
      [&](const auto& m) {
        for (int i = 0; i < u.size(); ++i) {
          if (std::isfinite(u[i])) v.u[i] = std::clamp(u[i], m.InputLower()[i], m.InputUpper()[i]);
        }
      },
      v.model);
}

void Plant::Advance(double duration_s) {
  const int steps = static_cast<int>(std::llround(duration_s / step_s_));
  for (int k = 0; k < steps; ++k) {
    for (PlantVehicle& v : vehicles_) {
      std::visit(
          [&](const auto& m) {
            using M = std::decay_t<decltype(m)>;
            const typename M::State before = v.x;
            v.actuators.Apply(v.u, step_s_, &v.u_eff);
            const typename M::Input u = v.u_eff;
            typename M::State after = Rk4Step(m, before, u, step_s_);
            m.ApplyStiction(before, u, &after);
            v.x = after;
          },
          v.model);
    }
    ++steps_;
  }
}

}  // namespace drhc
