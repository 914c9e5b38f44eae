// The socket-free cores of the processes and their wiring: where each core's
// envelopes go and when, driven by hand in virtual time (no sockets, no
// clock), and the lockstep link model.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <unistd.h>

#include "common/app/lockstep_fleet.h"
#include "common/config/scenario.h"
#include "common/link/link_faults.h"
#include "common/link/seeded_network.h"
#include "common/node/node_core.h"
#include "common/testbed/plant_core.h"
#include "common/testbed/radio_core.h"
#include "common/testbed/testbed_parts.h"
#include "common/testbed/vision_core.h"
#include "common/wire/codec.h"

namespace drhc {
namespace {

// A scenario of the repository, with overrides.
Scenario Load(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return LoadScenario(DRHC_SCENARIO_DIR "/" + name + ".yaml", overrides);
}

template <class T>
const T* PayloadOf(const Envelope& e) {
  return std::get_if<T>(&e.payload);
}

TEST(CoresTest, PlantSendsTruthToTheCameraOrASimulatedVehiclesNodeAtTheTruthRate) {
  // wheeled_formation_3_mixed_a: the leader (1) under the camera, 2 and 3 simulated.
  const Scenario sc = Load("wheeled_formation_3_mixed_a");
  std::ostringstream log;
  PlantCore plant(sc.testbed, &log);
  Outbox out;
  for (std::int64_t t = 0; t < 10'000; t += plant.step_us()) plant.Step(t, &out);  // 10 ms
  ASSERT_EQ(out.size(), 3u);  // one Truth per vehicle at 100 Hz
  EXPECT_EQ(out[0].to, Party::Vision());
  EXPECT_EQ(out[1].to, Party::Node(2));
  EXPECT_EQ(out[2].to, Party::Node(3));
  for (const Envelope& e : out) {
    EXPECT_EQ(e.send_us, 10'000);
    ASSERT_NE(PayloadOf<wire::Truth>(e), nullptr);
    EXPECT_EQ(PayloadOf<wire::Truth>(e)->time_us, 10'000);
  }
  EXPECT_NE(log.str().find(kPlantLogHeader), std::string::npos);
}

TEST(CoresTest, AnActuationActsFromTheFirstStepThatStartsAfterItArrives) {
  const Scenario sc = Load("testbed_wheeled");
  PlantCore plant(sc.testbed, nullptr);
  Outbox out;
  const wire::Actuation a{1, 0, {3.0, 3.0}};
  plant.OnMessage(Arrival{a, 0, 2'500, 0});  // arrives between the steps at 2 and 3 ms
  plant.Step(2'000, &out);
  EXPECT_EQ(plant.plant().vehicle(0).u, Eigen::Vector2d::Zero());
  plant.Step(3'000, &out);
  EXPECT_EQ(plant.plant().vehicle(0).u, Eigen::Vector2d(3.0, 3.0));
  // Not ours, or the wrong size: ignored.
  plant.OnMessage(Arrival{wire::Actuation{9, 0, {1.0, 1.0}}, 0, 3'000, 0});
  plant.OnMessage(Arrival{wire::Actuation{1, 0, {1.0}}, 0, 3'000, 0});
  plant.Step(4'000, &out);
  EXPECT_EQ(plant.plant().vehicle(0).u, Eigen::Vector2d(3.0, 3.0));
}

TEST(CoresTest, PlantTickCatchesUpAndCountsOverruns) {
  const Scenario sc = Load("testbed_wheeled");
  PlantCore plant(sc.testbed, nullptr);
  Outbox out;
  plant.Tick(CoreTime::Exact(0), &out);  // anchors
  plant.Tick(CoreTime::Exact(1'500), &out);
  EXPECT_EQ(plant.steps(), 1);
  EXPECT_EQ(plant.overruns(), 0);
  plant.Tick(CoreTime::Exact(10'000), &out);  // 9 steps at once: behind by more than two
  EXPECT_EQ(plant.steps(), 10);
  EXPECT_EQ(plant.overruns(), 1);
}

TEST(CoresTest, RadioFramesReachThePlantAfterTheLinkLatencyOrAreLost) {
  const Scenario none = Load("testbed_wheeled");
  RadioCore radio(none.testbed, nullptr, nullptr);
  Outbox out;
  radio.Tick(CoreTime::Exact(100'000), &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].to, Party::Plant());
  EXPECT_EQ(out[0].send_us, 100'000 + std::llround(none.testbed.radio.latency_s * 1e6));
  // Neutral (0 V) as the D/A makes it: within one step of 20 V / 2^12.
  for (const double v : PayloadOf<wire::Actuation>(out[0])->voltages) EXPECT_NEAR(v, 0.0, 0.005);
  // Every frame lost: logged, counted, nothing sent.
  const Scenario all = Load("testbed_wheeled", {"radio_bridge.loss_probability=1"});
  std::ostringstream frames;
  RadioCore lossy(all.testbed, &frames, nullptr);
  Outbox none_out;
  for (int k = 0; k < 5; ++k) lossy.Tick(CoreTime::Exact(k * lossy.frame_period_us()), &none_out);
  EXPECT_TRUE(none_out.empty());
  EXPECT_EQ(lossy.frames_lost(), 5);
  // neutral 1, armed 0, lost 1
  EXPECT_NE(frames.str().find("\n20000,1,1,0,1,"), std::string::npos) << frames.str();
}

TEST(CoresTest, RadioLogsEveryCommandAndCountsTheInvalidOnes) {
  const Scenario sc = Load("testbed_wheeled");
  std::ostringstream commands;
  RadioCore radio(sc.testbed, nullptr, &commands);
  wire::Command c;
  c.vehicle = 1;
  c.start_us = 0;
  c.dt_us = 20'000;
  c.num_inputs = 2;
  c.inputs = {1.0f, 1.0f, 1.0f, 1.0f};
  radio.OnMessage(Arrival{c, 0, 1'000, 0, Party::Node(1)});
  wire::Command other = c;
  other.vehicle = 7;  // no such channel
  radio.OnMessage(Arrival{other, 0, 2'000, 0, Party::Node(7)});
  EXPECT_EQ(radio.commands_received(), 2);
  EXPECT_EQ(radio.commands_invalid(), 1);
  EXPECT_EQ(radio.commands_wrong_sender(), 0);
  EXPECT_NE(commands.str().find("1000,1,0,1\n"), std::string::npos) << commands.str();
  EXPECT_NE(commands.str().find("2000,7,0,0\n"), std::string::npos) << commands.str();
}

TEST(CoresTest, ARepeatedCommandPlaysOnlyWhenItsFirstCopyWasLost) {
  const Scenario sc = Load("testbed_wheeled");
  RadioCore radio(sc.testbed, nullptr, nullptr);
  wire::Command c;
  c.vehicle = 1;
  c.start_us = 0;
  c.dt_us = 20'000;
  c.num_inputs = 2;
  c.inputs = std::vector<float>(2 * 50, 1.0f);
  radio.OnMessage(Arrival{c, 0, 1'000, 0, Party::Node(1)});
  radio.OnMessage(Arrival{c, 50'000, 51'000, 0, Party::Node(1)});  // its repeat
  EXPECT_EQ(radio.commands_repeated(), 1);
  EXPECT_EQ(radio.commands_invalid(), 0);
  // The next Command lost, its repeat arrives: it is new to the channel and plays.
  wire::Command next = c;
  next.start_us = 100'000;
  std::fill(next.inputs.begin(), next.inputs.end(), 2.0f);
  radio.OnMessage(Arrival{next, 150'000, 151'000, 0, Party::Node(1)});
  EXPECT_EQ(radio.commands_repeated(), 1);
  EXPECT_EQ(radio.commands_invalid(), 0);
  // A repeat from another sender is not one: it is the wrong sender's.
  radio.OnMessage(Arrival{next, 160'000, 161'000, 0, Party::Node(2)});
  EXPECT_EQ(radio.commands_repeated(), 1);
  EXPECT_EQ(radio.commands_wrong_sender(), 1);
}

// radio_bridge.report_played: every frame, each radio-driven vehicle's node
// hears what its channel played (neutral until armed, then the Command by
// its start), whether or not the FM link loses the frame; a simulated
// vehicle's node hears nothing. The node takes the word only from the radio,
// and a Command the radio never played is then not in force for its
// estimate (counted in commands_not_played).
TEST(CoresTest, ARadioThatReportsWhatItPlayedTellsTheNodeWhichCommandsNeverPlayed) {
  const Scenario sc = Load("wheeled_formation_3_mixed_a",
                           {"radio_bridge.report_played=true", "radio_bridge.loss_probability=1"});
  RadioCore radio(sc.testbed, nullptr, nullptr);
  NodeCore<WheeledModel> node(NodeConfigOf(sc, 1), nullptr);  // vehicle 1: under the camera
  const auto tick = [&](std::int64_t t) {
    Outbox out;
    radio.Tick(CoreTime{t, t, true}, &out);
    std::vector<wire::Actuation> reports;
    for (const Envelope& e : out) {
      EXPECT_NE(e.to, Party::Plant());  // every FM frame lost
      EXPECT_EQ(e.to, Party::Node(1));  // 2 and 3 are simulated
      reports.push_back(*PayloadOf<wire::Actuation>(e));
    }
    EXPECT_EQ(reports.size(), 1u);
    return reports.at(0);
  };
  EXPECT_EQ(tick(0).played, wire::Played::kNeutral);
  // The node's Commands, one per period from its steps; the radio gets all
  // but the fourth (lost), arms on the third and plays them by their start.
  node.OnMessage(Arrival{wire::Measurement{1, 0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}, 0, 1'000, 0});
  std::int64_t t = 20'000;
  for (std::int64_t step = 100'000; step <= 600'000; step += 100'000) {
    for (; t < step; t += 20'000) {
      const wire::Actuation r = tick(t);
      node.OnMessage(Arrival{r, t, t + 100, 0, Party::Radio()});
      if (t % 40'000 == 0) {  // the camera's frames, 25 Hz
        node.OnMessage(Arrival{wire::Measurement{1, t, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}, t,
                               t + 1'000, 0});
      }
    }
    const auto out = node.Step(step, step, [&](const StepResult&) { return step + 1'000; });
    ASSERT_TRUE(out);
    const wire::Command cmd = std::get<wire::Command>(node.Route(*out).at(0).payload);
    if (step != 400'000) radio.OnMessage(Arrival{cmd, step + 1'000, step + 1'200, 0, Party::Node(1)});
  }
  const wire::Actuation last = tick(t + 20'000);
  EXPECT_EQ(last.played, wire::Played::kCommand);
  EXPECT_EQ(last.command_start_us, 600'000);
  // Not armed for the first two; the fourth never came.
  EXPECT_EQ(node.summary().commands_not_played, 3);
  // No more Commands: T_cmd runs out and the radio goes neutral. That ends
  // the last one; those that played stay played.
  wire::Actuation r;
  for (t += 40'000; t <= 1'000'000; t += 20'000) {
    r = tick(t);
    node.OnMessage(Arrival{r, t, t + 100, 0, Party::Radio()});
  }
  EXPECT_EQ(r.played, wire::Played::kNeutral);
  EXPECT_EQ(node.summary().commands_not_played, 3);
  // The same word from anyone but the radio changes nothing.
  NodeCore<WheeledModel> other(NodeConfigOf(sc, 1), nullptr);
  other.OnMessage(Arrival{wire::Measurement{1, 0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}, 0, 1'000, 0});
  const auto first = other.Step(100'000, 100'000, [](const StepResult&) { return 101'000; });
  ASSERT_TRUE(first);
  wire::Actuation forged{1, 160'000, {0.0, 0.0}, wire::Played::kNeutral, 0};
  other.OnMessage(Arrival{forged, 160'000, 160'100, 0, Party::Node(2)});
  EXPECT_EQ(other.summary().commands_not_played, 0);
  other.OnMessage(Arrival{forged, 160'000, 160'100, 0, Party::Radio()});
  EXPECT_EQ(other.summary().commands_not_played, 1);
}

// rhc.resend_unplayed: a simulated leader's Command that its truths show
// never played goes again at each watchdog tick that finds it so, at most
// three times a step; one that plays goes no more,
// and without the option nothing goes again.
TEST(CoresTest, ACommandTheTruthShowsNeverPlayedIsSentAgain) {
  const auto resends = [](bool on, bool plays) {
    const Scenario sc =
        Load("wheeled_formation_3", {std::string("rhc.resend_unplayed=") + (on ? "true" : "false")});
    NodeCore<WheeledModel> leader(NodeConfigOf(sc, 1), nullptr);
    const auto truth = [&](std::int64_t t, wire::Played played, std::int64_t start) {
      leader.OnMessage(Arrival{wire::Truth{1, t, {2.37, 0.88, 0.0, 0.0, 0.0}, {0.0, 0.0}, played,
                                           start},
                               t, t + 100, 0});
    };
    truth(90'000, wire::Played::kNeutral, 0);
    const auto out = leader.Step(100'000, 100'000, [](const StepResult&) { return 101'000; });
    EXPECT_TRUE(out);
    const std::int64_t start = out->command.start_us;
    std::vector<std::int64_t> sent;  // the resent Commands' starts
    for (std::int64_t t = 110'000; t < 200'000; t += 10'000) {
      // The plant plays it from 130 ms on (a resend came), or never.
      const bool playing = plays && t >= 130'000;
      truth(t, playing ? wire::Played::kCommand : wire::Played::kNeutral, playing ? start : 0);
      for (const Envelope& e : leader.RepeatDue(t + 1'000)) {
        EXPECT_EQ(e.to, Party::Plant());
        sent.push_back(std::get<wire::Command>(e.payload).start_us);
      }
    }
    EXPECT_EQ(leader.summary().commands_resent, static_cast<std::int64_t>(sent.size()));
    for (const std::int64_t s : sent) EXPECT_EQ(s, start);
    return sent.size();
  };
  EXPECT_EQ(resends(true, false), 3u);  // 110, 120 and 130 ms showed it unplayed; at most 3
  EXPECT_EQ(resends(true, true), 2u);   // 110 and 120 ms; from 130 ms it plays
  EXPECT_EQ(resends(false, false), 0u);
}

// Vehicle 1's Command: 3 V on both inputs for 2 s (start_us set by the caller).
wire::Command ThreeVoltsForVehicleOne() {
  wire::Command c;
  c.vehicle = 1;
  c.dt_us = 20'000;
  c.num_inputs = 2;
  c.inputs.assign(100, 3.0f);
  return c;
}

// A radio whose process lost global time: every channel neutral at once, no
// command counts (its age cannot be checked), and once sync returns it
// re-arms only after K fresh commands.
TEST(CoresTest, AnUnsyncedRadioSendsNeutralAndTakesNoCommands) {
  const Scenario sc = Load("testbed_wheeled");
  RadioCore radio(sc.testbed, nullptr, nullptr);
  wire::Command c = ThreeVoltsForVehicleOne();
  const auto volts = [](const Outbox& out) {
    return std::get<wire::Actuation>(out.at(0).payload).voltages[0];
  };
  std::int64_t t = 0;
  Outbox out;
  for (int k = 0; k < 5; ++k, t += 20'000) {
    c.start_us = t;
    radio.OnMessage(Arrival{c, t, t, 0, Party::Node(1)});
    out.clear();
    radio.Tick(CoreTime::Exact(t), &out);
  }
  ASSERT_GT(volts(out), 1.0);  // armed and playing
  // Sync lost: the next frame is neutral, and commands are refused.
  for (int k = 0; k < 5; ++k, t += 20'000) {
    c.start_us = t;
    radio.OnMessage(Arrival{c, t, t, 0, Party::Node(1), false});
    out.clear();
    radio.Tick(CoreTime{t, t, false}, &out);
    EXPECT_NEAR(volts(out), 0.0, 0.005) << k;
  }
  EXPECT_EQ(radio.commands_unsynced(), 5);
  EXPECT_EQ(radio.commands_invalid(), 5);
  // Synced again: neutral until K (3) fresh commands re-arm it.
  for (int k = 0; k < 3; ++k, t += 20'000) {
    out.clear();
    radio.Tick(CoreTime::Exact(t), &out);
    EXPECT_NEAR(volts(out), 0.0, 0.005) << k;
    c.start_us = t;
    radio.OnMessage(Arrival{c, t, t, 0, Party::Node(1)});
  }
  out.clear();
  radio.Tick(CoreTime::Exact(t), &out);
  EXPECT_GT(volts(out), 0.0);
}

// An FM receiver's failsafe: neutral at boot, the radio's frames while they
// come, neutral again receiver_timeout_s after the last one, logged.
TEST(CoresTest, APlantReceiverHoldsNeutralWhenRadioFramesStop) {
  const Scenario sc =
      Load("testbed_wheeled", {"plant_sim.receiver_timeout_s=0.1",
                               "radio_bridge.channels[0].neutral_v=[0.5, -0.5]"});
  std::ostringstream log;
  PlantCore plant(sc.testbed, &log);
  Outbox out;
  const Eigen::Vector2d neutral(0.5, -0.5);
  EXPECT_EQ(plant.plant().vehicle(0).u, neutral);  // boot: no frame yet
  std::int64_t t = 0;
  for (; t < 500'000; t += 1'000) {
    if (t % 20'000 == 0) plant.OnMessage(Arrival{wire::Actuation{1, t, {2.0, 2.0}}, t, t, 0});
    plant.Step(t, &out);
  }
  EXPECT_EQ(plant.plant().vehicle(0).u, Eigen::Vector2d(2.0, 2.0));
  const std::int64_t last_frame = t - 20'000;
  for (; t < 1'000'000; t += 1'000) {
    plant.Step(t, &out);
    const bool expect_neutral = t - last_frame > 100'000;
    ASSERT_EQ(plant.plant().vehicle(0).u == neutral, expect_neutral) << t;
  }
  EXPECT_EQ(plant.receiver_failsafes(), 1);
  EXPECT_NE(log.str().find(",0.5,-0.5,1,1\n"), std::string::npos);  // synced, failsafe
  EXPECT_NE(log.str().find(",2,2,1,0\n"), std::string::npos);
}

// The FM link keeps its frames in order; the emulation's datagrams may not
// (the fault layer's jitter). A frame that arrives after a newer one is
// dropped and counted, so the vehicle never goes back to an older voltage.
TEST(CoresTest, APlantReceiverDropsARadioFrameOvertakenByANewerOne) {
  const Scenario sc = Load("testbed_wheeled");
  PlantCore plant(sc.testbed, nullptr);
  Outbox out;
  plant.OnMessage(Arrival{wire::Actuation{1, 20'000, {2.0, 2.0}}, 20'000, 21'000, 0});
  plant.OnMessage(Arrival{wire::Actuation{1, 0, {5.0, 5.0}}, 0, 21'500, 0});  // overtaken
  plant.Step(22'000, &out);
  EXPECT_EQ(plant.plant().vehicle(0).u, Eigen::Vector2d(2.0, 2.0));
  EXPECT_EQ(plant.frames_out_of_order(), 1);
  plant.OnMessage(Arrival{wire::Actuation{1, 40'000, {3.0, 3.0}}, 40'000, 41'000, 0});
  plant.Step(42'000, &out);
  EXPECT_EQ(plant.plant().vehicle(0).u, Eigen::Vector2d(3.0, 3.0));
  EXPECT_EQ(plant.frames_out_of_order(), 1);
}

// The radio's frames fall at k / frame_hz + frame_phase_s of global time in
// lockstep (and in the process: NodeProcessTest); a phase of a frame or
// more, or off the plant's steps, is refused.
TEST(CoresTest, RadioFramesFallAtTheScenariosPhase) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("drhc_phase_" + std::to_string(::getpid()));
  RunLockstepFleet(Load("wheeled_circle_exp1", {"radio_bridge.frame_phase_s=0.007"}),
                   dir.string(), 0.5);
  std::ifstream csv(dir / "radio.csv");
  std::string line;
  std::getline(csv, line);  // header
  int frames = 0;
  while (std::getline(csv, line)) {
    const long long t = std::stoll(line.substr(0, line.find(',')));
    EXPECT_EQ(((t - 7'000) % 20'000 + 20'000) % 20'000, 0) << t;
    ++frames;
  }
  EXPECT_GT(frames, 25);
  std::filesystem::remove_all(dir);
  EXPECT_THROW(Load("wheeled_circle_exp1", {"radio_bridge.frame_phase_s=0.02"}), std::exception);
  EXPECT_THROW(RunLockstepFleet(Load("wheeled_circle_exp1", {"radio_bridge.frame_phase_s=0.0075"}),
                                dir.string(), 0.1),
               std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(CoresTest, RadioTakesAVehiclesCommandsOnlyFromThatVehiclesNode) {
  const Scenario sc = Load("testbed_wheeled");
  RadioCore radio(sc.testbed, nullptr, nullptr);
  wire::Command c = ThreeVoltsForVehicleOne();
  // Forged: vehicle 1's commands from node 2, from the plant's sender id and
  // from an unknown sender, each often enough to arm a channel.
  const std::optional<Party> forgers[] = {Party::Node(2), Party::Plant(), std::nullopt};
  std::int64_t t = 0;
  for (const auto& from : forgers) {
    for (int k = 0; k < 10; ++k, t += 20'000) {
      c.start_us = t;
      radio.OnMessage(Arrival{c, t, t, 0, from});
    }
  }
  EXPECT_EQ(radio.commands_received(), 30);
  EXPECT_EQ(radio.commands_wrong_sender(), 30);
  EXPECT_EQ(radio.commands_invalid(), 30);
  // The channel stayed disarmed: its frames are the neutral 0 V (to the D/A's
  // 12-bit step over ±10 V, 4.9 mV).
  Outbox out;
  radio.Tick(CoreTime::Exact(t), &out);
  ASSERT_EQ(out.size(), 1u);
  for (const double v : std::get<wire::Actuation>(out[0].payload).voltages) {
    EXPECT_NEAR(v, 0.0, 0.005);
  }
  // The same commands from node 1 arm it and come through.
  for (int k = 0; k < 10; ++k, t += 20'000) {
    c.start_us = t;
    radio.OnMessage(Arrival{c, t, t, 0, Party::Node(1)});
  }
  out.clear();
  radio.Tick(CoreTime::Exact(t), &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_GT(std::get<wire::Actuation>(out[0].payload).voltages[0], 1.0);
}

TEST(CoresTest, CameraSendsEachNodeItsFramesStampedWithTheCaptureTime) {
  const Scenario sc = Load("testbed_wheeled", {"vision_emulator.delay_min_s=0.03",
                                                "vision_emulator.delay_max_s=0.03"});
  std::ostringstream log;
  VisionCore vision(sc.testbed, &log);
  ASSERT_EQ(vision.cameras(), 1u);
  Outbox out;
  for (std::int64_t t = 0; t <= 500'000; t += 1'000) {
    if (t % 10'000 == 0) {
      const wire::Truth truth{1, t, {1.0, 2.0, 0.5, 0.0, 0.0}, {0.0, 0.0}};
      vision.OnMessage(Arrival{truth, t, t, 0});
      vision.OnMessage(Arrival{wire::Truth{9, t, {0, 0, 0, 0, 0}, {0, 0}}, t, t, 0});  // unseen
    }
    vision.Tick(t, &out);
  }
  ASSERT_GE(out.size(), 5u);
  for (const Envelope& e : out) {
    EXPECT_EQ(e.to, Party::Node(1));
    const auto* m = PayloadOf<wire::Measurement>(e);
    ASSERT_NE(m, nullptr);
    EXPECT_EQ(m->capture_time_us % 40'000, 0);  // 25 Hz frame instants
    EXPECT_GE(e.send_us - m->capture_time_us, 30'000);  // at least the injected delay
    EXPECT_NEAR(m->pose[0], 1.0, 0.02);
  }
  EXPECT_EQ(vision.frames_dropped(), 0u);
  EXPECT_NE(log.str().find(kVisionLogHeader), std::string::npos);
}

TEST(CoresTest, ANodesOutputGoesToTheRadioOrThePlantAndToTheNodesThatUseItsPlan) {
  const Scenario sc = Load("wheeled_formation_3_mixed_a");
  // Vehicle 1 is under the camera: its Command goes to the radio; 2 and 3 use its plan.
  NodeCore<WheeledModel> leader(NodeConfigOf(sc, 1), nullptr);
  NodeOutput out;
  out.sent_us = 123;
  Outbox box = leader.Route(out);
  ASSERT_EQ(box.size(), 3u);
  EXPECT_EQ(box[0].to, Party::Radio());
  EXPECT_NE(PayloadOf<wire::Command>(box[0]), nullptr);
  EXPECT_EQ(box[1].to, Party::Node(2));
  EXPECT_EQ(box[2].to, Party::Node(3));
  EXPECT_NE(PayloadOf<wire::StatePlan>(box[2]), nullptr);
  for (const Envelope& e : box) EXPECT_EQ(e.send_us, 123);
  // Vehicle 3 is simulated: straight to the plant, and nobody uses its plan.
  NodeCore<WheeledModel> last(NodeConfigOf(sc, 3), nullptr);
  box = last.Route(out);
  ASSERT_EQ(box.size(), 1u);
  EXPECT_EQ(box[0].to, Party::Plant());
}

// actuator_model: fan_maps: the hovercraft leader plans in the fans'
// effective volts and commands the FM voltages of their nominal maps, never
// past where the maps saturate; the same leader on (54)'s FM volts asks for
// more from this start (far behind its reference).
TEST(CoresTest, AFanMapsNodeCommandsTheFmVoltagesOfItsEffectiveInputs) {
  // No wall-clock budget to speak of: an instrumented build (scripts/sanitize)
  // solves 3-10 times slower, and a solve over budget commands neutral.
  const std::string budget = "fleet.vehicles[0].solver.time_budget_s=10";
  const Scenario linear = Load("hovercraft_formation_3", {budget});
  const Scenario fans =
      Load("hovercraft_formation_3", {budget, "fleet.vehicles[0].actuator_model=fan_maps"});
  ASSERT_TRUE(fans.vehicles[0].fan_maps);
  const auto command = [](const Scenario& sc) {
    NodeCore<HovercraftModel> leader(NodeConfigOf(sc, 1), nullptr);
    const auto& x0 = sc.testbed.plant.vehicles[0].initial_state;
    leader.OnMessage(Arrival{wire::Measurement{1, 0, {x0[3], x0[4], x0[5]}, {0.0, 0.0, 0.0}}, 0,
                             30'000, 0});
    const auto out = leader.Step(100'000, 100'000, [](const StepResult&) { return 105'000; });
    EXPECT_TRUE(out.has_value());
    return out ? out->command.inputs : std::vector<float>{};
  };
  const Actuators::Fan main = Actuators::MainFan(), tail = Actuators::TailFan();
  const std::vector<float> lin = command(linear), fan = command(fans);
  ASSERT_EQ(lin.size(), fan.size());
  ASSERT_GT(fan.size(), 2u);
  float lin_max = 0;
  for (std::size_t k = 0; k < fan.size(); k += 2) {
    lin_max = std::max(lin_max, lin[k]);
    EXPECT_GE(fan[k], 0.0f) << k;
    EXPECT_LE(fan[k], main.saturation_high_v() + 1e-6) << k;
    EXPECT_GE(fan[k + 1], tail.saturation_low_v() - 1e-6) << k;
    EXPECT_LE(fan[k + 1], tail.saturation_high_v() + 1e-6) << k;
  }
  EXPECT_GT(lin_max, 1.0f);  // on (54)'s FM volts it asks past any saturation
  EXPECT_GT(*std::max_element(fan.begin(), fan.end()), 0.1f);  // and this one does drive
}

// The camera stops: once the measurement is older than the limit the node
// plans nothing (no prediction, no solve), commands neutral, shares no plan,
// says so once; when frames return it plans again.
TEST(CoresTest, ANodeWithAStaleMeasurementCommandsNeutralAndResumesWithFrames) {
  const Scenario sc = Load("wheeled_formation_3_mixed_a", {"fleet.rhc.max_measurement_age_s=0.3"});
  std::ostringstream log;
  NodeCore<WheeledModel> leader(NodeConfigOf(sc, 1), &log);  // under the camera
  const auto frame = [&](std::int64_t t) {
    leader.OnMessage(
        Arrival{wire::Measurement{1, t, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}, t, t + 30'000, 0});
  };
  const auto step = [&](std::int64_t t) {
    return leader.Step(t, t, [&](const StepResult&) { return t + 5'000; });
  };
  std::vector<std::string> changes;
  const auto watch = [&](std::int64_t t) {
    for (const std::string& c : leader.Changes(t)) changes.push_back(c);
  };
  std::int64_t t = 0, next_frame = 0, last_capture = 0;
  const auto frames_until = [&](std::int64_t until) {  // 25 Hz
    for (; next_frame <= until; next_frame += 40'000) frame(last_capture = next_frame);
  };
  for (; t < 1'000'000; t += 100'000) {
    frames_until(t);
    watch(t);
    const auto out = step(t);
    ASSERT_TRUE(out);
    EXPECT_TRUE(out->share_plan);
    EXPECT_EQ(leader.Route(*out).size(), 3u);  // the radio and two followers
  }
  EXPECT_TRUE(changes.empty());
  for (; t < 2'000'000; t += 100'000) {  // the camera is stopped
    watch(t);
    const auto out = step(t);
    ASSERT_TRUE(out);  // a step always commands something
    if (t - last_capture <= 300'000) {
      EXPECT_TRUE(out->share_plan) << t;
      continue;
    }
    EXPECT_FALSE(out->share_plan) << t;
    const Outbox box = leader.Route(*out);
    ASSERT_EQ(box.size(), 1u);
    EXPECT_EQ(box[0].to, Party::Radio());
    for (const float u : PayloadOf<wire::Command>(box[0])->inputs) EXPECT_EQ(u, 0.0f);
    EXPECT_EQ(out->plan.iterations, 0);
  }
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_NE(changes[0].find("older than the limit"), std::string::npos) << changes[0];
  EXPECT_GT(leader.summary().stale_measurement_steps, 5);
  EXPECT_NE(log.str().find(",not_solved,"), std::string::npos);
  next_frame = t - 40'000;  // frames are back
  frames_until(t);
  watch(t);
  const auto out = step(t);
  ASSERT_TRUE(out);
  EXPECT_TRUE(out->share_plan);
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_NE(changes[1].find("fresh again"), std::string::npos) << changes[1];
}

// rhc.command_lead_s: on the fly, each step's Command and shared plan start
// the lead after the step (so a Command late by less than that still starts
// on time), planned from the state predicted to then; without it they start
// at the step (18).
TEST(CoresTest, ACommandLeadStartsThePlanThatLongAfterItsStep) {
  const auto first_step = [](const std::vector<std::string>& overrides) {
    const Scenario sc = Load("wheeled_formation_3_mixed_a", overrides);
    NodeCore<WheeledModel> leader(NodeConfigOf(sc, 1), nullptr);  // under the camera
    leader.OnMessage(Arrival{wire::Measurement{1, 0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}, 0, 30'000, 0});
    const std::int64_t t = 100'000;
    const auto out = leader.Step(t, t, [&](const StepResult&) { return t + 5'000; });
    EXPECT_TRUE(out);
    const Outbox box = leader.Route(*out);
    EXPECT_EQ(box.size(), 3u);
    const wire::Command* cmd = PayloadOf<wire::Command>(box.at(0));
    const wire::StatePlan* plan = PayloadOf<wire::StatePlan>(box.at(1));
    EXPECT_TRUE(cmd && plan);
    EXPECT_EQ(cmd->start_us, plan->plan_start_us);
    return cmd->start_us - t;
  };
  EXPECT_EQ(first_step({}), 0);
  EXPECT_EQ(first_step({"fleet.rhc.command_lead_s=0.02"}), 20'000);
  // Retarded actuation (17) is a whole period's lead.
  EXPECT_EQ(first_step({"fleet.rhc.actuation=retarded"}), 100'000);
  // Both at once, or a lead past the period, is a scenario error naming it.
  for (const std::string bad : {"fleet.rhc.command_lead_s=0.02,fleet.rhc.actuation=retarded",
                                "fleet.rhc.command_lead_s=0.2"}) {
    std::vector<std::string> overrides;
    std::stringstream in(bad);
    for (std::string o; std::getline(in, o, ',');) overrides.push_back(o);
    try {
      Load("wheeled_formation_3_mixed_a", overrides);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("command_lead_s"), std::string::npos) << e.what();
    }
  }
}

// Separation in fleet order: a node keeps apart only from the vehicles
// listed before it, and shares its plan for separation only with those after
// it (the vehicles with an edge to it still get it); mutual: everyone with
// everyone.
TEST(CoresTest, SeparationInFleetOrderYieldsOnlyToTheVehiclesBeforeIt) {
  const Scenario ordered = Load("wheeled_formation_6", {"rhc.separation_m=0.05",
                                                        "rhc.separation_priority=fleet_order"});
  EXPECT_EQ(NodeConfigOf(ordered, 3).separation_ahead, std::vector<int>({1, 2}));
  EXPECT_EQ(NodeConfigOf(ordered, 3).plan_recipients, std::vector<int>({2, 4, 5, 6}));
  EXPECT_TRUE(NodeConfigOf(ordered, 1).separation_ahead.empty());  // it yields to nobody
  EXPECT_EQ(NodeConfigOf(ordered, 6).plan_recipients, std::vector<int>({3, 5}));  // its edges
  const Scenario mutual = Load("wheeled_formation_6", {"rhc.separation_m=0.05"});
  EXPECT_TRUE(NodeConfigOf(mutual, 3).separation_ahead.empty());
  EXPECT_EQ(NodeConfigOf(mutual, 3).plan_recipients, std::vector<int>({1, 2, 4, 5, 6}));
}

// A vehicle whose plans stop (its node died or froze) comes to rest once its
// commands time out (T_cmd). The separation term keeps apart from it where
// its last plan put it then, not along that plan, and still does once it is
// LOST.
TEST(CoresTest, SeparationHoldsASilentVehicleWhereItsLastPlanPutItAtTCmd) {
  const Scenario sc = Load("wheeled_formation_3", {"rhc.separation_m=0.05"});
  const NodeConfig cfg = NodeConfigOf(sc, 2);
  const std::int64_t t_cmd = std::llround(sc.testbed.radio.channel.command_timeout_s * 1e6);
  ASSERT_GT(t_cmd, 100'000);
  NodeCore<WheeledModel> node(cfg, nullptr);
  const Eigen::Vector2d at(2.37, 0.88);
  // A plan of vehicle id from t: from `from`, driving +x at 0.4 m/s for 1 s.
  const auto plan = [&](std::uint16_t id, std::int64_t t, const Eigen::Vector2d& from) {
    wire::StatePlan p;
    p.vehicle = id;
    p.state_time_us = t;
    p.plan_start_us = t;
    p.plan_dt_us = 20'000;
    for (int k = 0; k <= 50; ++k) {
      p.positions.push_back({static_cast<float>(from.x() + 0.4 * 0.02 * k), static_cast<float>(from.y())});
    }
    node.OnMessage(Arrival{p, t, t, 0});
  };
  // Vehicle 3 sends one plan at 0 and falls silent; the leader keeps sending.
  plan(3, 0, at + Eigen::Vector2d(-0.3, 0.05));
  const auto x3 = [&](std::int64_t t) { return at.x() - 0.3 + 0.4 * t * 1e-6; };
  for (std::int64_t t = 0; t <= 600'000; t += 100'000) {
    node.OnMessage(Arrival{wire::Truth{2, t, {at.x(), at.y(), 0.0, 0.0, 0.0}, {0.0, 0.0}}, t, t, 0});
    plan(1, t, at + Eigen::Vector2d(0.0, 0.5));
    ASSERT_TRUE(node.Step(t, t, [&](const StepResult&) { return t + 2'000; }));
    const auto q = node.KeptApartAt(3, t + 500'000);
    ASSERT_TRUE(q.has_value()) << "at " << t << " µs vehicle 3 is not kept apart from";
    // Heard within T_cmd: along its plan; silent longer: held at 0 + T_cmd.
    const std::int64_t held = t > t_cmd ? t_cmd : t + 500'000;
    EXPECT_NEAR(q->x(), x3(held), 1e-5) << "at " << t << " µs";
  }
  EXPECT_EQ(node.summary().lost_events, 1);  // LOST after 500 ms, and still kept apart from
}

// The separation term's slots go to the vehicles whose plans come nearest
// this one's over the term's window (0.2 s), not to one whose plan meets it
// only at the horizon's end: four vehicles standing 8 cm around the leader
// keep the four slots from a fifth 0.8 m off that drives at it at 1 m/s.
TEST(CoresTest, SeparationSlotsGoToTheVehiclesNearestOverTheTermsWindow) {
  const Scenario sc = Load("wheeled_formation_6", {"rhc.separation_m=0.05"});
  ASSERT_EQ(sc.rhc.separation_slots, 4);
  ASSERT_NEAR(sc.rhc.separation_horizon_s, 0.2, 1e-12);
  NodeCore<WheeledModel> leader(NodeConfigOf(sc, 1), nullptr);
  const Eigen::Vector2d at(2.37, 0.88);
  // Vehicle id's plan from t = 0: from `from` at `v` (m/s) for 1 s.
  const auto plan = [&](std::uint16_t id, const Eigen::Vector2d& from, const Eigen::Vector2d& v) {
    wire::StatePlan p;
    p.vehicle = id;
    p.plan_dt_us = 20'000;
    for (int k = 0; k <= 50; ++k) {
      const Eigen::Vector2d q = from + v * 0.02 * k;
      p.positions.push_back({static_cast<float>(q.x()), static_cast<float>(q.y())});
    }
    leader.OnMessage(Arrival{p, 0, 0, 0});
  };
  const Eigen::Vector2d rest = Eigen::Vector2d::Zero();
  plan(2, at + Eigen::Vector2d(0.08, 0.0), rest);
  plan(3, at + Eigen::Vector2d(-0.08, 0.0), rest);
  plan(4, at + Eigen::Vector2d(0.0, 0.08), rest);
  plan(5, at + Eigen::Vector2d(0.0, -0.08), rest);
  plan(6, at + Eigen::Vector2d(0.8, 0.0), Eigen::Vector2d(-1.0, 0.0));  // at the leader at 0.8 s
  leader.OnMessage(Arrival{wire::Truth{1, 0, {at.x(), at.y(), 0.0, 0.0, 0.0}, {0.0, 0.0}}, 0, 0, 0});
  ASSERT_TRUE(leader.Step(0, 0, [](const StepResult&) { return 2'000; }));
  for (const int id : {2, 3, 4, 5}) EXPECT_TRUE(leader.KeptApartAt(id, 0).has_value()) << id;
  EXPECT_FALSE(leader.KeptApartAt(6, 0).has_value());
}

// A follower that has heard no neighbour yet has nothing to plan from.
// Without separation it sends nothing; with it, it tells every vehicle where
// it stands (a plan of standing still, and neutral to its actuator), so no
// vehicle plans through it before its first real plan.
TEST(CoresTest, AWaitingFollowerSharesWhereItStandsWhenSeparationIsOn) {
  const Eigen::Vector2d at(2.2834, 0.93);
  const auto first_step = [&](const std::vector<std::string>& sets) {
    const Scenario sc = Load("wheeled_formation_6", sets);
    NodeCore<WheeledModel> node(NodeConfigOf(sc, 4), nullptr);
    node.OnMessage(Arrival{wire::Truth{4, 0, {at.x(), at.y(), 0.0, 0.0, 0.0}, {0.0, 0.0}}, 0, 0, 0});
    return node.Step(0, 0, [](const StepResult&) { return 2'000; });
  };
  EXPECT_FALSE(first_step({}).has_value());
  const auto out = first_step({"rhc.separation_m=0.05"});
  ASSERT_TRUE(out.has_value());
  EXPECT_TRUE(out->share_plan);
  ASSERT_FALSE(out->plan.positions.empty());
  for (const auto& p : out->plan.positions) {
    EXPECT_NEAR(p[0], at.x(), 1e-6);
    EXPECT_NEAR(p[1], at.y(), 1e-6);
  }
  for (const float u : out->command.inputs) EXPECT_EQ(u, 0.0f);
}

// With separation on, a node's first step that has heard none of the others
// only says where it stands: no first plan drives blind through vehicles
// it has not heard (wheeled_formation_6's leader reversed to 4.1 cm of
// vehicle 2). A period later, with their plans, it plans; one that heard
// another before its first step plans at once, and without the term the
// first step always plans.
TEST(CoresTest, AFirstStepThatHeardNoOneStandsWhenSeparationIsOn) {
  const Eigen::Vector2d at(2.37, 0.88);  // (77), the leader's start
  const auto truth = [&](NodeCore<WheeledModel>& node, std::int64_t t) {
    node.OnMessage(Arrival{wire::Truth{1, t, {at.x(), at.y(), 0.0, 0.0, 0.0}, {0.0, 0.0}}, t, t, 0});
  };
  const auto standing = [&](NodeCore<WheeledModel>& node, std::int64_t t) {
    for (const std::uint16_t id : {2, 3}) {  // the two followers behind it, at rest
      wire::StatePlan p;
      p.vehicle = id;
      p.state_time_us = t;
      p.plan_start_us = t;
      p.plan_dt_us = 20'000;
      p.positions.assign(51, {static_cast<float>(at.x() - 0.0866),
                              static_cast<float>(at.y() + (id == 2 ? 0.05 : -0.05))});
      node.OnMessage(Arrival{p, t, t, 0});
    }
  };
  const auto moves = [](const NodeOutput& out) {
    for (const float u : out.command.inputs) {
      if (u != 0.0f) return true;
    }
    return false;
  };
  const auto step = [](NodeCore<WheeledModel>& node, std::int64_t t) {
    return node.Step(t, t, [t](const StepResult&) { return t + 2'000; });
  };
  const Scenario on = Load("wheeled_formation_6", {"rhc.separation_m=0.05"});
  NodeCore<WheeledModel> leader(NodeConfigOf(on, 1), nullptr);
  truth(leader, 0);
  const auto first = step(leader, 0);
  ASSERT_TRUE(first.has_value());
  EXPECT_FALSE(moves(*first));
  EXPECT_TRUE(first->share_plan);
  ASSERT_FALSE(first->plan.positions.empty());
  for (const auto& p : first->plan.positions) {
    EXPECT_NEAR(p[0], at.x(), 1e-6);
    EXPECT_NEAR(p[1], at.y(), 1e-6);
  }
  standing(leader, 50'000);
  truth(leader, 100'000);
  const auto second = step(leader, 100'000);
  ASSERT_TRUE(second.has_value());
  EXPECT_TRUE(moves(*second));
  // Heard before its first step: it plans at once.
  NodeCore<WheeledModel> told(NodeConfigOf(on, 1), nullptr);
  standing(told, 0);
  truth(told, 0);
  const auto at_once = step(told, 0);
  ASSERT_TRUE(at_once.has_value());
  EXPECT_TRUE(moves(*at_once));
  // Without the term the first step plans.
  NodeCore<WheeledModel> off(NodeConfigOf(Load("wheeled_formation_6"), 1), nullptr);
  truth(off, 0);
  const auto plain = step(off, 0);
  ASSERT_TRUE(plain.has_value());
  EXPECT_TRUE(moves(*plain));
}

// The leader's reference governor: a follower whose edge to the leader is
// 0.2 m off slows the leader's reference to 1 / (1 + 0.2 / g) of real time;
// once the follower is in its place the reference runs at full speed again.
// The followers share their plans with a governed leader.
TEST(CoresTest, AGovernedLeaderWaitsForItsFormation) {
  const double g = 0.05;
  const Scenario sc = Load("wheeled_formation_3", {"rhc.leader_governor_m=0.05"});
  const NodeConfig cfg = NodeConfigOf(sc, 1);
  ASSERT_EQ(cfg.followers.size(), 2u);  // vehicles 2 and 3 keep an edge to it
  EXPECT_EQ(NodeConfigOf(sc, 2).plan_recipients, std::vector<int>({1, 3}));
  EXPECT_EQ(NodeConfigOf(Load("wheeled_formation_3"), 2).plan_recipients, std::vector<int>({3}));
  NodeCore<WheeledModel> leader(cfg, nullptr);
  const Eigen::Vector2d at(2.37, 0.88);
  const auto truth = [&](std::int64_t t) {
    leader.OnMessage(Arrival{wire::Truth{1, t, {at.x(), at.y(), 0.0, 0.0, 0.0}, {0.0, 0.0}}, t, t, 0});
  };
  // Followers 2 and 3 at distance d of the leader (r_ij 0.1 m), at rest.
  const auto follower_plans = [&](std::int64_t t, double d) {
    for (const std::uint16_t id : {2, 3}) {
      wire::StatePlan p;
      p.vehicle = id;
      p.state_time_us = t;
      p.plan_start_us = t;
      p.plan_dt_us = 20'000;
      p.positions.assign(51, {static_cast<float>(at.x() - d), static_cast<float>(at.y())});
      leader.OnMessage(Arrival{p, t, t, 0});
    }
  };
  std::int64_t t = 0;
  const auto run = [&](int steps, double d) {
    for (int k = 0; k < steps; ++k, t += 100'000) {
      truth(t);
      follower_plans(t, d);
      ASSERT_TRUE(leader.Step(t, t, [&](const StepResult&) { return t + 2'000; }));
    }
  };
  run(11, 0.3);  // 0.2 m off: τ runs at 1 / (1 + 0.2 / g) = 0.2
  const double slow_lag = leader.summary().reference_lag_s;
  EXPECT_NEAR(slow_lag, 1.0 * (1.0 - 1.0 / (1.0 + 0.2 / g)), 1e-3);
  run(10, 0.1);  // in place (the first of these steps still runs at the old rate)
  EXPECT_NEAR(leader.summary().reference_lag_s, slow_lag + 0.1 * (1.0 - 1.0 / (1.0 + 0.2 / g)),
              1e-3);
}

// A leader whose first step comes mid-run (its node restarted, or synced
// late) stood while its reference ran on: it reads the reference from the
// point nearest where it stands, ramped up from rest, instead of chasing the
// reference at t (RhcSettings::rejoin_ramp_s).
TEST(CoresTest, ALeaderThatStartsLateRejoinsItsReferenceFromWhereItStands) {
  const PositionReference path = ThesisCircle76();  // wheeled_formation_3's leader's
  const Eigen::Vector2d at = path(2.0);              // it stands where the reference was at 2 s
  const auto first_step = [&](const std::vector<std::string>& overrides, std::int64_t t) {
    auto leader = std::make_unique<NodeCore<WheeledModel>>(
        NodeConfigOf(Load("wheeled_formation_3", overrides), 1), nullptr);
    leader->OnMessage(
        Arrival{wire::Truth{1, t, {at.x(), at.y(), 0.0, 0.0, 0.0}, {0.0, 0.0}}, t, t, 0});
    EXPECT_TRUE(leader->Step(t, t, [&](const StepResult&) { return t + 2'000; }));
    return leader;
  };
  const auto position = [](const ReferenceState& x) { return Eigen::Vector2d(x[0], x[1]); };

  auto late = first_step({}, 5'000'000);  // first step at 5 s
  const double t1 = late->PlanStart(5'000'000) * 1e-6;
  EXPECT_LT((position(late->ReferenceAt(t1)) - at).norm(), 0.005);  // nearest point, 10 ms apart
  // One second on, the ramp (2 s) has covered 1² / (2·2) = 0.25 s of the path.
  EXPECT_LT((position(late->ReferenceAt(t1 + 1.0)) - path(2.25)).norm(), 0.005);
  EXPECT_NEAR(late->summary().reference_lag_s, t1 - 2.0 + 1.0, 0.011);
  const std::vector<std::string> said = late->Changes(5'000'000);
  ASSERT_EQ(said.size(), 1u);
  EXPECT_NE(said[0].find("rejoins its reference"), std::string::npos) << said[0];

  // Off (rejoin_ramp_s 0), or a first step on time: the reference at t.
  auto chasing = first_step({"rhc.rejoin_ramp_s=0"}, 5'000'000);
  EXPECT_LT((position(chasing->ReferenceAt(t1)) - path(t1)).norm(), 1e-9);
  EXPECT_EQ(chasing->summary().reference_lag_s, 0.0);
  auto on_time = first_step({}, 0);
  EXPECT_LT((position(on_time->ReferenceAt(1.0)) - path(1.0)).norm(), 1e-9);
  // Late but where its reference is then (its vehicle went on playing its
  // last plan): it goes on with the reference at t.
  const std::int64_t t2 = 2'000'000 - late->PlanStart(0);  // its plan starts at 2 s
  auto on_its_way = first_step({}, t2);
  EXPECT_NEAR(on_its_way->PlanStart(t2) * 1e-6, 2.0, 1e-9);
  EXPECT_LT((position(on_its_way->ReferenceAt(3.0)) - path(3.0)).norm(), 1e-9);
  EXPECT_EQ(on_its_way->summary().reference_lag_s, 0.0);
}

TEST(CoresTest, ANodeLogsEveryPlanItReceivesWithItsDelay) {
  const Scenario sc = Load("wheeled_formation_3");
  std::ostringstream rx;
  NodeCore<WheeledModel> node(NodeConfigOf(sc, 2), nullptr, &rx);
  wire::StatePlan p;
  p.vehicle = 1;
  node.OnMessage(Arrival{p, 1'000, 1'250, -7});
  EXPECT_EQ(rx.str(), std::string(kNodeRxLogHeader) + "\n1250,1,250,-7\n");
  EXPECT_EQ(node.summary().comm_delay_us.count(), 1u);
  EXPECT_EQ(*node.summary().comm_delay_us.Quantile(0.5), 250.0);
}

TEST(CoresTest, TheLinkModelDelaysWithinItsBoundsAndKeepsEachPairInOrder) {
  SeededNetwork net(50e-6, 300e-6, 7);
  for (int k = 0; k < 100; ++k) {
    net.Send(Party::Node(1), {Party::Node(2), k * 10, wire::Heartbeat{}});
    net.Send(Party::Plant(), {Party::Vision(), k * 10, wire::Heartbeat{}});
  }
  std::map<std::pair<Party, Party>, std::int64_t> last;
  int n = 0;
  while (const auto d = net.Due(1'000'000)) {
    ++n;
    EXPECT_GE(d->at_us - d->sent_us, 50);
    EXPECT_LE(d->at_us - d->sent_us, 300 + 990);  // FIFO may hold one behind an earlier one
    std::int64_t& l = last[{d->from, d->to}];
    EXPECT_GE(d->sent_us, l);  // never reordered within a pair
    l = d->sent_us;
  }
  EXPECT_EQ(n, 200);
  EXPECT_FALSE(net.Due(1'000'000));
}

// A run's testbed starts before t = 0 (lockstep.start_s, −0.5 s): what it
// sends then arrives after its own delay, not held back to t = 0 (a node's
// first step at 0 needs the frames of the moments before it).
TEST(CoresTest, TheLinkModelDeliversWhatWasSentBeforeZeroOnTime) {
  SeededNetwork net(50e-6, 300e-6, 7);
  for (int k = 0; k < 50; ++k) {
    net.Send(Party::Plant(), {Party::Node(1), -500'000 + k * 10'000, wire::Heartbeat{}});
  }
  int n = 0;
  while (const auto d = net.Due(1'000'000)) {
    ++n;
    EXPECT_GE(d->at_us - d->sent_us, 50);
    EXPECT_LE(d->at_us - d->sent_us, 300);
  }
  EXPECT_EQ(n, 50);
}

// The fault layer's fates at their configured rates, over 200 000 datagrams:
// independent loss, Gilbert–Elliott bursts of mean length 1/burst_exit,
// delays within [delay, delay + jitter (+ reorder_s)], duplicates,
// corruption; nothing in a blackout; the same seed gives the same fates.
TEST(CoresTest, TheFaultLayerDrawsEachFateAtItsRate) {
  LinkFaultSettings s;
  LinkFaultConfig& c = s.links[static_cast<int>(LinkKind::kPlans)];
  c.loss = 0.2;
  c.burst_enter = 0.01;
  c.burst_exit = 0.25;  // bursts of 4 on average
  c.delay_s = 0.001;
  c.jitter_s = 0.03;
  c.reorder = 0.05;
  c.duplicate = 0.01;
  c.corrupt = 0.001;
  c.blackouts_s = {{1.0, 2.0}};
  std::ostringstream log;
  LinkFaultLayer layer(s, 7, "node_7", &log), twin(s, 7, "node_7", nullptr);
  const int n = 200'000;
  int runs = 0, in_run = 0, run_total = 0, copies = 0;
  bool in_blackout_sent = false, same = true, commands_touched = false;
  for (int k = 0; k < n; ++k) {
    const std::int64_t t = 2'000'000 + k;  // after the blackout
    const FaultOutcome f = layer.Decide(LinkKind::kPlans, t, "node_1");
    const FaultOutcome g = twin.Decide(LinkKind::kPlans, t, "node_1");
    same = same && f.fate == g.fate && f.copies == g.copies && f.extra_delay_us == g.extra_delay_us;
    if (f.fate == FaultOutcome::Fate::kBurstLost) {
      ++in_run;
    } else if (in_run) {
      ++runs;
      run_total += in_run;
      in_run = 0;
    }
    if (f.fate != FaultOutcome::Fate::kSent) continue;
    copies += f.copies;
    for (int i = 0; i < f.copies; ++i) {
      ASSERT_GE(f.extra_delay_us[i], 1'000);
      ASSERT_LE(f.extra_delay_us[i], 1'000 + 30'000 + 20'000);
    }
    const FaultOutcome other = layer.Decide(LinkKind::kCommands, t, "radio_bridge");
    commands_touched = commands_touched || other.fate != FaultOutcome::Fate::kSent ||
                       other.copies != 1 || other.extra_delay_us[0] != 0;
  }
  for (std::int64_t t = 1'000'000; t < 2'000'000; t += 1'000) {
    in_blackout_sent = in_blackout_sent ||
                       layer.Decide(LinkKind::kPlans, t, "node_1").fate == FaultOutcome::Fate::kSent;
  }
  EXPECT_TRUE(same);
  EXPECT_FALSE(commands_touched);  // another link, without faults
  EXPECT_FALSE(in_blackout_sent);
  const LinkFaultCounts& k = layer.counts();
  const double burst_share = 0.01 / (0.01 + 0.25);  // the chain's bad share: 3.8 %
  EXPECT_NEAR(k.burst_lost / double(n), burst_share, 0.004);
  EXPECT_NEAR(k.lost / double(n), 0.2 * (1 - burst_share), 0.005);
  EXPECT_NEAR(run_total / double(runs), 4.0, 0.3);
  EXPECT_NEAR(k.duplicated / double(n), 0.01 * 0.77, 0.0015);
  EXPECT_NEAR(k.reordered / double(copies), 0.05, 0.004);
  EXPECT_NEAR(k.corrupted / double(copies), 0.001, 0.0003);
  EXPECT_EQ(k.blackout, 1000);
  // Summed over senders (SeededNetwork::fault_counts), field by field.
  LinkFaultCounts twice;
  twice += k;
  twice += k;
  EXPECT_EQ(twice, (LinkFaultCounts{2 * k.datagrams, 2 * k.lost, 2 * k.burst_lost,
                                    2 * k.blackout, 2 * k.delayed, 2 * k.reordered,
                                    2 * k.duplicated, 2 * k.corrupted}));
  EXPECT_NE(log.str().find(",node_7,plans,node_1,burst_lost,0\n"), std::string::npos);
  // Without faults no draw is made: a lockstep run without them is unchanged.
  LinkFaultLayer none(LinkFaultSettings{}, 7, "node_7", nullptr);
  EXPECT_FALSE(none.active());
  EXPECT_EQ(none.Decide(LinkKind::kPlans, 0, "x").fate, FaultOutcome::Fate::kSent);
}

// A corrupted copy really has one bit flipped, and the decoder rejects it.
TEST(CoresTest, ACorruptedDatagramIsRejectedByTheDecoder) {
  LinkFaultSettings s;
  s.links[static_cast<int>(LinkKind::kOther)].corrupt = 1.0;
  LinkFaultLayer layer(s, 1, "node_1", nullptr);
  wire::Encoder enc(1, 1, std::nullopt);
  wire::Decoder dec(wire::DecoderConfig{});
  int rejected = 0;
  for (int k = 0; k < 1000; ++k) {
    std::vector<std::uint8_t> bytes = enc.Encode(wire::Heartbeat{}, k);
    const std::vector<std::uint8_t> clean = bytes;
    ASSERT_TRUE(layer.Decide(LinkKind::kOther, k, "x").corrupt[0]);
    layer.Corrupt(&bytes);
    int flipped = 0;
    for (std::size_t i = 0; i < bytes.size(); ++i) flipped += __builtin_popcount(bytes[i] ^ clean[i]);
    ASSERT_EQ(flipped, 1);
    rejected += dec.Decode(std::span(bytes.data(), bytes.size()), false, 0) ? 0 : 1;
  }
  EXPECT_EQ(rejected, 1000);
}

}  // namespace
}  // namespace drhc
