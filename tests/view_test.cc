// The viewer without sockets: what the page is sent (FleetView's frame:
// poses, plans, edge errors, collisions, clearance), a replay rebuilt from a
// real lockstep run's logs (seek, speed, the end), the HTTP routes and the
// page's messages, and the nodes' NodeStatus to the viewer.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/app/lockstep_fleet.h"
#include "common/config/scenario.h"
#include "common/link/envelope.h"
#include "common/node/node_core.h"
#include "common/view/viewer_app.h"

namespace drhc::view {
namespace {

using nlohmann::json;

Scenario Load(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return LoadScenario(DRHC_SCENARIO_DIR "/" + name + ".yaml", overrides);
}

// A hovercraft's Truth at (x, y), heading 0.5 rad.
wire::Truth TruthAt(int id, std::int64_t t_us, double x, double y) {
  const ModelFacts& f = Facts(ModelKind::kHovercraft);
  std::vector<double> s(static_cast<std::size_t>(f.nx), 0.0);
  s[f.pose_x] = x;
  s[f.pose_y] = y;
  s[f.pose_theta] = 0.5;
  return {static_cast<std::uint16_t>(id), t_us, s, {}};
}

const json& VehicleIn(const json& frame, int id) {
  for (const json& v : frame["vehicles"]) {
    if (v["id"] == id) return v;
  }
  throw std::runtime_error("no vehicle " + std::to_string(id) + " in the frame");
}

TEST(ViewTest, SceneHasTheArenaObstaclesReferencesAndEdges) {
  const Scene s = SceneOf(Load("hovercraft_formation_3"), "h3");
  ASSERT_EQ(s.vehicles.size(), 3u);
  ASSERT_EQ(s.obstacles.size(), 1u);
  ASSERT_EQ(s.references.size(), 1u);  // the leader's (91)
  EXPECT_EQ(s.edges.size(), 3u);
  EXPECT_DOUBLE_EQ(s.safety_m, 0.05);  // no separation term: the default
  // The arena holds the obstacle and the whole reference.
  for (const Eigen::Vector2d& p : s.references[0].points) {
    EXPECT_TRUE((p.array() >= s.lo.array()).all() && (p.array() <= s.hi.array()).all());
  }
  const json j = ToJson(s);
  EXPECT_EQ(j["vehicles"].size(), 3u);
  EXPECT_EQ(j["obstacles"][0]["r"], s.obstacles[0].radius_m);
}

TEST(ViewTest, FrameHasEdgeErrorsTheClosestPairCollisionsAndClearance) {
  const Scene s = SceneOf(Load("hovercraft_formation_3"), "h3");
  FleetView v(s);
  // 1 and 2 are 4 cm apart (a collision at 5 cm), 3 is 0.3 m from 1; the
  // edges want 0.1 m each.
  v.OnPayload(TruthAt(1, 1000, 1.0, 1.0));
  v.OnPayload(TruthAt(2, 1000, 1.04, 1.0));
  v.OnPayload(TruthAt(3, 1000, 1.0, 1.3));
  v.OnPayload(TruthAt(3, 500, 9.0, 9.0));  // older, reordered: ignored
  const json f = v.Frame(1000);
  EXPECT_EQ(VehicleIn(f, 3)["truth"][0], 1.0);
  for (const json& e : f["edges"]) {
    if (e["from"] == 2 && e["to"] == 1) {
      EXPECT_NEAR(e["error"].get<double>(), 0.06, 1e-9);
    }
    if (e["from"] == 3 && e["to"] == 1) {
      EXPECT_NEAR(e["error"].get<double>(), 0.2, 1e-9);
    }
  }
  EXPECT_NEAR(f["separation"]["m"].get<double>(), 0.04, 1e-9);
  ASSERT_EQ(f["collisions"].size(), 1u);
  EXPECT_EQ(f["collisions"][0]["a"], 1);
  EXPECT_EQ(f["collisions"][0]["b"], 2);
  // Clearance: centre to the obstacle's circle.
  const ObstacleConfig& o = s.obstacles[0];
  for (const json& c : f["clearance"]) {
    if (c["id"] != 1) continue;
    EXPECT_NEAR(c["m"].get<double>(), (Eigen::Vector2d(1.0, 1.0) - o.center_m).norm() - o.radius_m,
                1e-4);
  }
}

TEST(ViewTest, FrameCarriesPlansCameraPosesAndNodeStatus) {
  const Scene s = SceneOf(Load("hovercraft_formation_3"), "h3");
  FleetView v(s);
  wire::StatePlan plan;
  plan.vehicle = 2;
  plan.plan_start_us = 2'000'000;
  plan.plan_dt_us = 20'000;
  plan.positions = {{1.0f, 1.0f}, {1.1f, 1.0f}};
  v.OnPayload(plan);
  v.OnPayload(wire::Measurement{2, 1'950'000, {1.01, 0.99, 0.4}, {}});
  wire::NodeStatus st{2, 2'000'000, 3.5f, 4, 0, wire::NodeStatus::kFallback, 1, 2, 60.0f, 0.3f,
                      25.0f, {{1, 1, 20.0f}, {3, 3, 700.0f}}};
  v.OnPayload(st);
  v.OnPayload(wire::Measurement{77, 1, {}, {}});  // not a fleet vehicle: ignored
  const json f = v.Frame(2'100'000);
  const json& j = VehicleIn(f, 2);
  EXPECT_EQ(j["plan"].size(), 2u);
  EXPECT_NEAR(j["measured_age_s"].get<double>(), 0.15, 1e-9);
  EXPECT_EQ(j["status"]["iterations"], 4);
  EXPECT_EQ(j["status"]["fallback"], true);
  EXPECT_EQ(j["status"]["neighbours"][1]["state"], "lost");
  EXPECT_EQ(j["status"]["solver"], "success");
  EXPECT_NEAR(j["status"]["age_s"].get<double>(), 0.1, 1e-9);
  EXPECT_FALSE(VehicleIn(f, 1).contains("status"));
  EXPECT_EQ(v.frames(), 1u);
}

// A real run folder: a short lockstep run of the hovercraft formation.
class ReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("view_test_" + std::to_string(::getpid())));
    const Scenario sc = Load("hovercraft_formation_3");
    RunLockstepFleet(sc, dir_->string(), 1.5);
    scene_ = new Scene(SceneOf(sc, "h3"));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete scene_;
  }
  static std::filesystem::path* dir_;
  static Scene* scene_;
};
std::filesystem::path* ReplayTest::dir_ = nullptr;
Scene* ReplayTest::scene_ = nullptr;

TEST_F(ReplayTest, TheLogsBecomeEveryKindOfPayloadInTimeOrder) {
  const auto events = LoadRunEvents(dir_->string(), *scene_);
  std::map<std::size_t, int> kinds;
  for (std::size_t k = 0; k < events.size(); ++k) {
    ++kinds[events[k].payload.index()];
    if (k) {
      EXPECT_LE(events[k - 1].t_us, events[k].t_us);
    }
  }
  EXPECT_GT(kinds[wire::Payload(wire::Truth{}).index()], 3 * 40);  // 25 Hz × 2 s × 3
  EXPECT_GT(kinds[wire::Payload(wire::Measurement{}).index()], 3 * 25);
  EXPECT_EQ(kinds[wire::Payload(wire::StatePlan{}).index()],
            kinds[wire::Payload(wire::NodeStatus{}).index()]);
  // A step per 0.1 s each from its first measurement on.
  EXPECT_GE(kinds[wire::Payload(wire::NodeStatus{}).index()], 3 * 12);
}

TEST_F(ReplayTest, PlaysSeeksBackAndForthAndPausesAtTheEnd) {
  Replay r(*scene_, LoadRunEvents(dir_->string(), *scene_));
  EXPECT_TRUE(r.playing());
  r.Advance(1.0);
  const std::int64_t at1 = r.now_us();
  EXPECT_EQ(at1, r.start_us() + 1'000'000);
  const json forward = r.Frame();
  EXPECT_TRUE(VehicleIn(forward, 1).contains("truth"));
  // Back to the start: the view is rebuilt, nothing from later is in it.
  r.Seek(-100.0);
  EXPECT_EQ(r.now_us(), r.start_us());
  EXPECT_LT(r.view().truths(), 10u);
  // Forward again to 1 s by seeking: the same frame as playing there.
  r.Seek(at1 * 1e-6);
  EXPECT_EQ(r.Frame()["vehicles"], forward["vehicles"]);
  r.SetSpeed(1000.0);
  EXPECT_DOUBLE_EQ(r.speed(), Replay::kMaxSpeed);
  r.Advance(10.0);
  EXPECT_EQ(r.now_us(), r.end_us());
  EXPECT_FALSE(r.playing());
}

TEST_F(ReplayTest, AMalformedLogIsAnErrorNamingTheFileAndLine) {
  const auto bad = *dir_ / "bad";
  std::filesystem::create_directories(bad);
  std::filesystem::copy_file(*dir_ / "plant.csv", bad / "plant.csv");
  {
    std::ifstream in(*dir_ / "node_2.csv");
    std::string header, row;
    std::getline(in, header);
    std::getline(in, row);
    std::ofstream out(bad / "node_2.csv");
    out << header << '\n' << "x" << row.substr(row.find(',')) << '\n' << row << '\n';
  }
  try {
    LoadRunEvents(bad.string(), *scene_);
    FAIL() << "a row with t_s 'x' was taken";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("node_2.csv: line 2"), std::string::npos) << what;
    EXPECT_NE(what.find("'x'"), std::string::npos) << what;
  }
}

TEST_F(ReplayTest, RoutesServeThePageSceneFrameAndStatusAndRefuseTheRest) {
  ViewerApp app(*scene_, {{"/", {"text/html", "<html>"}}}, LoadRunEvents(dir_->string(), *scene_));
  EXPECT_EQ(app.Handle("GET", "/").body, "<html>");
  EXPECT_EQ(app.Handle("GET", "/?x=1").status, 200);
  EXPECT_EQ(json::parse(app.Handle("GET", "/scene.json").body)["vehicles"].size(), 3u);
  EXPECT_TRUE(json::parse(app.Handle("GET", "/frame.json").body).contains("replay"));
  EXPECT_EQ(json::parse(app.Handle("GET", "/status").body)["mode"], "replay");
  EXPECT_EQ(app.Handle("GET", "/../etc/passwd").status, 404);
  EXPECT_EQ(app.Handle("POST", "/").status, 405);
  EXPECT_EQ(app.bad_requests(), 2u);
}

TEST_F(ReplayTest, ThePagesMessagesDriveTheReplayAndBadOnesGetAnError) {
  ViewerApp app(*scene_, {}, LoadRunEvents(dir_->string(), *scene_));
  app.OnClientOpen(1);
  EXPECT_FALSE(app.OnClientMessage(1, R"({"pause": true})"));
  app.Advance(1.0);
  EXPECT_EQ(json::parse(app.FrameText())["replay"]["playing"], false);
  EXPECT_FALSE(app.OnClientMessage(1, R"({"seek": 1.0})"));
  EXPECT_NEAR(json::parse(app.FrameText())["t"].get<double>(), 1.0, 1e-3);
  EXPECT_FALSE(app.OnClientMessage(1, R"({"speed": 2})"));
  EXPECT_FALSE(app.OnClientMessage(1, R"({"report": {"frames": 5}})"));
  EXPECT_TRUE(app.OnClientMessage(1, "not json"));
  EXPECT_TRUE(app.OnClientMessage(1, R"({"seek": "soon"})"));
  EXPECT_TRUE(app.OnClientMessage(1, R"({"jump": 1})"));
  EXPECT_TRUE(app.OnClientMessage(1, R"([1, 2])"));
  app.OnClientClose(1);
  const json s = app.Status();
  EXPECT_EQ(s["client_errors"], 4);
  EXPECT_EQ(s["clients"], 0);
  EXPECT_EQ(s["pages"]["1"]["report"]["frames"], 5);  // kept after the page closed
  EXPECT_EQ(s["pages"]["1"]["open"], false);
}

TEST(ViewTest, ALiveViewRefusesPlayerCommands) {
  const Scene scene = SceneOf(Load("hovercraft_formation_3"), "h3");
  ViewerApp app(scene, {}, [] { return std::optional<std::int64_t>(5'000'000); });
  app.OnPayload(TruthAt(1, 4'990'000, 1.0, 1.0));
  EXPECT_TRUE(app.OnClientMessage(1, R"({"pause": true})"));
  const json f = json::parse(app.FrameText());
  EXPECT_EQ(f["synced"], true);
  EXPECT_NEAR(VehicleIn(f, 1)["truth_age_s"].get<double>(), 0.01, 1e-9);
}

TEST(ViewTest, ANodeSendsItsPlanAndStatusToTheViewerOnlyWhenThereIsOne) {
  for (const bool viewer : {false, true}) {
    const Scenario sc = Load("hovercraft_formation_3",
                             viewer ? std::vector<std::string>{"viewer.address=127.0.0.1:9199"}
                                    : std::vector<std::string>{});
    NodeCore<HovercraftModel> core(NodeConfigOf(sc, 1), nullptr);
    wire::Measurement m{1, 0, {2.5, 2.75, 0.0}, {0, 0, 0}};
    core.OnMessage(Arrival{m, 0, 0});
    const auto out = core.Step(0, 0, [](const StepResult&) { return std::int64_t{3000}; });
    ASSERT_TRUE(out);
    int to_viewer = 0;
    for (const Envelope& e : core.Route(*out)) {
      if (e.to != Party::Viewer()) continue;
      ++to_viewer;
      if (const auto* st = std::get_if<wire::NodeStatus>(&e.payload)) {
        EXPECT_EQ(st->vehicle, 1);
        EXPECT_EQ(st->step_us, 0);
        EXPECT_NEAR(st->measurement_age_ms, 0.0f, 1e-6);
      }
    }
    EXPECT_EQ(to_viewer, viewer ? 2 : 0);  // its StatePlan and its NodeStatus
  }
}

}  // namespace
}  // namespace drhc::view
