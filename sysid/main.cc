// sysid: least-squares identification (thesis chapters 3-4) from the step
// tests of an open-loop run folder (scripts/experiment sysid_hovercraft,
// sysid_wheeled or sysid_motor). Per model (rig motors: per side): every identification data set on
// its own and all of them stacked (common/sysid/identify.h), the thesis's uncertainty (largest
// deviation of a data set's estimate from the stacked one) and the fit's standard errors, the
// held-out runs simulated against their measurements, a table per model (true value, identified ±
// uncertainty, thesis value) in RUN_DIR/sysid.md and the identified parameters in
// RUN_DIR/identified_MODEL.yaml (motor_left, motor_right for the rig), a
// file a scenario can name as a vehicle's
// nominal model (fleet.vehicles[].nominal_params).
//
//   sysid RUN_DIR [--form integral|derivative] [--kernel FRAMES]
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "common/config/scenario.h"
#include "common/testbed/testbed_parts.h"
#include "common/util/cli.h"
#include "common/sysid/identify.h"

namespace {

using namespace drhc;

constexpr const char* kUsage =
    "usage: sysid RUN_DIR [--form integral|derivative] [--kernel FRAMES]\n"
    "  integral (default): (43)/(55) against modulating functions over --kernel camera\n"
    "    frames (200);\n"
    "  derivative: the thesis's form, derivatives by central differences.\n";

std::string Fixed(double v, int digits = 4) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

// What one table identifies: the vehicles of a model (rig motors and bench
// fans: of one side), named as the report and the parameter file call them,
// with the thesis's values.
template <class Params>
struct Group {
  ModelKind model;
  std::string title, file_stem;
  int side;  // rig motors and bench fans: the index into Facts(model).sides
  Params thesis;
  std::string thesis_source;
};

// A model's data sets: camera frames, or a bench fan's plant-log samples.
template <class Model>
using DataSetOf = std::conditional_t<std::is_same_v<Model, FanBenchModel>, BenchDataSet, IdDataSet>;

// The held-out runs simulated with the identified and with the true model.
template <class Model>
void ValidateHeldOut(const Model& identified, const std::vector<IdDataSet>& val_sets,
                     const std::vector<int>& val_ids, const typename Model::Params& truth,
                     const std::filesystem::path& dir, std::ostream& md) {
  for (std::size_t i = 0; i < val_sets.size(); ++i) {
    const ValidationResult r = drhc::Validate(identified, val_sets[i]);
    const ValidationResult t = drhc::Validate(Model(truth), val_sets[i]);
    md << "Validation run (vehicle " << val_ids[i] << ", " << Fixed(val_sets[i].back().t_s, 3)
       << " s): position RMS " << Fixed(100 * r.position_rms_m, 3) << " cm, heading RMS "
       << Fixed(r.heading_rms_rad, 3) << " rad, rate RMS " << Fixed(r.rate_rms_rad_s, 3)
       << " rad/s with the identified model; " << Fixed(100 * t.position_rms_m, 3) << " cm, "
       << Fixed(t.heading_rms_rad, 3) << " rad, " << Fixed(t.rate_rms_rad_s, 3)
       << " rad/s with the plant's true parameters (what the camera, the radio and the "
          "friction model leave; the rate is the camera's finite difference).\n\n";
    std::ofstream csv(dir / ("validation_" + std::to_string(val_ids[i]) + ".csv"));
    csv << "t_s,x,y,theta,sim_x,sim_y,sim_theta,rate,sim_rate\n" << std::setprecision(9);
    for (const auto& row : r.trace) {
      for (std::size_t c = 0; c < row.size(); ++c) csv << (c ? "," : "") << row[c];
      csv << '\n';
    }
  }
}

// One group's identification, report and parameter file.
template <class Model, class Params>
void Identify(const Scenario& sc, const std::filesystem::path& dir, const Group<Params>& group,
              const IdOptions& opt, std::ostream& md) {
  const std::string model = ToString(group.model);
  const ParamFields<Params>& fields = IdentifiedFields(static_cast<const Params*>(nullptr));
  constexpr bool kBench = std::is_same_v<Model, FanBenchModel>;
  std::vector<DataSetOf<Model>> id_sets, val_sets;
  std::vector<int> id_ids, val_ids;
  std::optional<Params> truth;
  std::map<int, int> side;
  for (const VehicleConfig& pv : sc.testbed.plant.vehicles) side[pv.id] = pv.side;
  for (const FleetVehicle& v : sc.vehicles) {
    if (v.model != group.model || !v.schedule || side[v.id] != group.side) continue;
    // An Actuation reaches the plant a link latency after its radio frame
    // and takes effect at the plant's next step (1 ms): against a 50 ms
    // motor time constant that millisecond alone biases a1 and a2 by 2 %.
    // The logs in the run folder (the scenario's paths may be another copy's).
    const auto in_dir = [&](const std::string& log) {
      return (dir / std::filesystem::path(log).filename()).string();
    };
    DataSetOf<Model> d;
    if constexpr (kBench) {
      d = LoadBenchDataSet(in_dir(sc.testbed.plant.log), v.id);
    } else {
      d = LoadDataSet(in_dir(sc.testbed.vision.log), in_dir(sc.testbed.radio.log), v.id,
                      sc.testbed.radio.latency_s + sc.testbed.plant.step_s);
    }
    (v.validation_run ? val_sets : id_sets).push_back(std::move(d));
    (v.validation_run ? val_ids : id_ids).push_back(v.id);
    for (const VehicleConfig& pv : sc.testbed.plant.vehicles) {
      if (pv.id == v.id && !truth) truth = std::get<Model>(TrueModel(pv)).params();
    }
  }
  if (id_sets.empty()) return;
  const auto identify = [&](const std::vector<DataSetOf<Model>>& sets) {
    if constexpr (kBench) {
      return IdentifyFanMap(sets);
    } else if constexpr (std::is_same_v<Model, HovercraftModel>) {
      return IdentifyHovercraft(sets, opt);
    } else if constexpr (std::is_same_v<Model, MotorModel>) {
      return IdentifyMotor(sets, opt);
    } else {
      const WheeledParams n;
      return IdentifyWheeled(sets, n.wheel_radius_m, n.half_axle_m, opt);
    }
  };
  const ParamSet all = identify(id_sets);
  std::vector<ParamSet> each;
  for (const DataSetOf<Model>& s : id_sets) each.push_back(identify({s}));
  const Params& thesis = group.thesis;
  md << "## " << group.title << "\n\nIdentification data sets: vehicles";
  for (int id : id_ids) md << ' ' << id;
  md << " of the run (stacked); the true values are the plant's (parameter seed), the thesis's "
        "the nominal ones ("
     << group.thesis_source << ", common/models/nominal_params.h).\n\n"
     << "| parameter | true | identified | ± spread (thesis) | ± std error | error | thesis |";
  for (int id : id_ids) md << " set " << id << " |";
  md << "\n|---|---|---|---|---|---|---|";
  for (std::size_t i = 0; i < id_ids.size(); ++i) md << "---|";
  md << '\n';
  std::ofstream params(dir / ("identified_" + group.file_stem + ".yaml"));
  params << "# Identified by build/bin/sysid from " << dir.string() << "\nmodel: " << model << '\n';
  for (const auto& [name, field] : fields) {
    const double t = truth ? (*truth).*field : NAN;
    md << "| " << name << " | " << Fixed(t) << " | ";
    const auto it = all.find(name);
    if (it == all.end()) {
      md << "not identifiable | | | | " << Fixed(thesis.*field) << " |";
    } else {
      double spread = 0.0;
      for (const ParamSet& e : each) {
        if (const auto j = e.find(name); j != e.end()) {
          spread = std::max(spread, std::abs(j->second.value - it->second.value));
        }
      }
      md << Fixed(it->second.value) << " | " << Fixed(spread, 2) << " | "
         << Fixed(it->second.std_error, 2) << " | " << Fixed(100.0 * (it->second.value - t) / t, 2)
         << " % | " << Fixed(thesis.*field) << " |";
      params << name << ": " << std::setprecision(9) << it->second.value << '\n';
    }
    for (const ParamSet& e : each) {
      const auto j = e.find(name);
      md << ' ' << (j == e.end() ? std::string("–") : Fixed(j->second.value)) << " |";
    }
    md << '\n';
  }
  md << '\n';
  if constexpr (kBench) {
    md << "A set marked – holds fewer than five input levels (a step holds one): (48)'s five "
          "coefficients are not identifiable from it alone.\n\n";
  } else {
    ValidateHeldOut(Model(WithIdentified(thesis, all)), val_sets, val_ids, *truth, dir, md);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir_arg;
  IdOptions opt;
  try {
    cli::Args args(argc, argv);
    while (args.Next()) {
      const std::string a = args.flag();
      if (a == "--help" || a == "-h") {
        std::cout << kUsage;
        return 0;
      } else if (a == "--form") {
        const std::string f = args.Value();
        if (f == "integral") {
          opt.form = IdForm::kIntegral;
        } else if (f == "derivative") {
          opt.form = IdForm::kDerivative;
        } else {
          throw std::invalid_argument("--form must be integral or derivative, got '" + f + "'");
        }
      } else if (a == "--kernel") {
        opt.kernel_frames = static_cast<int>(cli::Positive(a, args.Value()));
      } else if (a.rfind("--", 0) == 0 || !dir_arg.empty()) {
        throw std::invalid_argument("unknown argument '" + a + "'");
      } else {
        dir_arg = a;
      }
    }
    if (dir_arg.empty()) throw std::invalid_argument("RUN_DIR is required");
  } catch (const std::exception& e) {
    std::cerr << "sysid: " << e.what() << "\n" << kUsage;
    return 2;
  }
  const std::filesystem::path dir(dir_arg);
  try {
    const Scenario sc = LoadScenario((dir / "scenario.yaml").string());
    // The camera's σ's weigh position against angle noise in the standard
    // errors (an ideal camera keeps the defaults' ratio).
    const VisionConfig& cam = sc.testbed.vision.camera;
    if (cam.sigma_position_m > 0 || cam.sigma_angle_rad > 0) {
      opt.sigma_position_m = cam.sigma_position_m;
      opt.sigma_angle_rad = cam.sigma_angle_rad;
    }
    std::ostringstream md;
    md << "# System identification: " << dir.filename().string() << "\n\n";
    Identify<HovercraftModel, HovercraftParams>(
        sc, dir, {ModelKind::kHovercraft, "hovercraft (Table 6)", "hovercraft", 0, {}, "Table 6"}, opt, md);
    Identify<WheeledModel, WheeledParams>(
        sc, dir, {ModelKind::kWheeled, "wheeled (Table 3)", "wheeled", 0, {}, "Table 3"}, opt, md);
    Identify<MotorModel, MotorParams>(sc, dir,
                                      {ModelKind::kMotor, "left motor on the rig (Table 1)", "motor_left",
                                       0, MotorParams::Left(), "Table 1"},
                                      opt, md);
    Identify<MotorModel, MotorParams>(sc, dir,
                                      {ModelKind::kMotor, "right motor on the rig (Table 2)", "motor_right",
                                       1, MotorParams::Right(), "Table 2"},
                                      opt, md);
    Identify<FanBenchModel, FanBenchParams>(sc, dir,
                                            {ModelKind::kFan, "tail fan's duty cycle on the bench (Table 4)",
                                             "fan_tail", 0, FanBenchParams::Tail(), "Table 4"},
                                            opt, md);
    Identify<FanBenchModel, FanBenchParams>(sc, dir,
                                            {ModelKind::kFan, "main fan's duty cycle on the bench (Table 5)",
                                             "fan_main", 1, FanBenchParams::Main(), "Table 5"},
                                            opt, md);
    std::ofstream out(dir / "sysid.md");
    out << md.str();
    if (!out.flush()) throw std::runtime_error("cannot write " + (dir / "sysid.md").string());
    std::cout << md.str() << "sysid: wrote " << (dir / "sysid.md").string() << '\n';
  } catch (const std::exception& e) {
    std::cerr << "sysid: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
