#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "common/wire/codec.h"

namespace drhc::wire {
namespace {

Key TestKey(std::uint8_t seed) {
  Key k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(seed * 31 + i);
  return k;
}

std::vector<Payload> OneOfEach() {
  StatePlan plan;
  plan.vehicle = 3;
  plan.state_time_us = 1'000'000;
  plan.state = {1.0, 2.0, 0.5, 13.0, 17.0};
  plan.plan_start_us = 1'000'000;
  plan.plan_dt_us = 20'000;
  for (int k = 0; k < 50; ++k) plan.positions.push_back({0.01f * k, -0.02f * k});
  plan.solve_ms = 1.7f;
  plan.iterations = 2;
  plan.status = 1;
  plan.num_inputs = 2;  // its planned inputs, as a node of fleet.mode neighbourhood shares them
  for (int k = 0; k < 50; ++k) plan.inputs.insert(plan.inputs.end(), {0.1f * k, -0.1f * k});
  Command cmd;
  cmd.vehicle = 3;
  cmd.start_us = 1'000'000;
  cmd.dt_us = 20'000;
  cmd.num_inputs = 2;
  for (int k = 0; k < 100; ++k) cmd.inputs.push_back(0.1f * k - 5.0f);
  return {TimeBeacon{123456789},
          TimeSyncRequest{42},
          TimeSyncReply{1, 2, 3},
          Truth{2, 5000, {0.1, 0.2, 0.3, 4.0, 5.0, 6.0}, {1.5, -0.5}, Played::kCommand, 4000},
          Measurement{2, 4000, {1.6, 1.2, 0.7}, {0.1, -0.2, 0.3}},
          plan,
          cmd,
          Actuation{2, 7000, {3.0, -2.5}, Played::kCommand, 6000},
          Heartbeat{1, 0},
          Ping{9, 100},
          Pong{9, 100, 150},
          NodeStatus{3, 1'000'000, 2.5f, 4, 1, NodeStatus::kFallback, 2, 1, 41.0f, 0.25f, 37.5f,
                     {{1, 1, 12.0f}, {2, 3, 900.0f}}}};
}

TEST(WireTest, EveryMessageTypeRoundTrips) {
  for (bool sign : {false, true}) {
    std::optional<Key> key;
    if (sign) key = TestKey(1);
    Encoder enc(7, 1000, key);
    Decoder dec({key, {}});
    for (const Payload& p : OneOfEach()) {
      const auto bytes = enc.Encode(p, 555);
      const auto m = dec.Decode(bytes);
      ASSERT_TRUE(m) << "type " << int(TypeOf(p)) << ": " << ToString(dec.last_reject());
      EXPECT_EQ(m->payload, p);
      EXPECT_EQ(m->header.type, TypeOf(p));
      EXPECT_EQ(m->header.sender, 7);
      EXPECT_EQ(m->header.epoch, 1000u);
      EXPECT_EQ(m->header.send_time_us, 555);
      EXPECT_EQ(m->header.flags, sign ? kFlagSigned : 0);
    }
    EXPECT_EQ(dec.stats().accepted, OneOfEach().size());
    EXPECT_EQ(dec.stats().total_rejected(), 0u);
  }
}

TEST(WireTest, DatagramSizeIsTheEncodedSize) {
  Encoder enc(7, 1000);
  for (const Payload& p : OneOfEach()) EXPECT_EQ(DatagramSize(p), enc.Encode(p, 1'000'000).size());
  // A wheeled StatePlan of 51 positions: 521 bytes, and 921 with its 50
  // samples of 2 inputs (fleet.mode neighbourhood; docs/approaches.md).
  StatePlan plan;
  plan.state.assign(5, 0.0);
  plan.plan_dt_us = 20'000;
  plan.positions.assign(51, {0.0f, 0.0f});
  EXPECT_EQ(DatagramSize(plan), 521u);
  plan.num_inputs = 2;
  plan.inputs.assign(100, 0.0f);
  EXPECT_EQ(DatagramSize(plan), 921u);
}

TEST(WireTest, SendTimesBeforeTheExperimentsZeroAreAccepted) {
  // clock_master --zero-in makes global time negative for a while: replies
  // and plans sent then must get through; absurd stamps must not.
  Encoder enc(7, 1000);
  Decoder dec({std::nullopt, {}});
  const auto early = dec.Decode(enc.Encode(Heartbeat{}, -2'000'000));
  ASSERT_TRUE(early) << ToString(dec.last_reject());
  EXPECT_EQ(early->header.send_time_us, -2'000'000);
  EXPECT_FALSE(dec.Decode(enc.Encode(Heartbeat{}, -kMaxSendTimeUs - 1)));
  EXPECT_EQ(dec.last_reject(), Reject::kBadField);
}

// Every payload time is range-checked against its datagram's stamp (60 s):
// a Truth that jumps 1e12 µs, a capture, plan or command start from another
// era, a reply whose master times run backwards are bad fields, and change
// no state; the same payloads within the bound pass.
TEST(WireTest, PayloadTimesFarFromTheirStampAreRejected) {
  Encoder enc(7, 1000);
  Decoder dec({std::nullopt, {}});
  const std::int64_t now = 5'000'000;
  const std::int64_t far = now + 1'000'000'000'000;  // 1e12 µs on
  StatePlan plan;
  plan.vehicle = 3;
  plan.state_time_us = now;
  plan.plan_start_us = far;
  Command cmd;
  cmd.vehicle = 3;
  cmd.start_us = now - kMaxStampSkewUs - 1;
  cmd.dt_us = 20'000;
  cmd.num_inputs = 1;
  cmd.inputs = {0.5f};
  const std::vector<Payload> bad = {Truth{2, far, {1, 2, 3}, {0.5}},
                                    Truth{2, now, {1, 2, 3}, {0.5}, Played::kCommand, far},
                                    Truth{2, now, {1, 2, 3}, {0.5}, static_cast<Played>(3), now},
                                    Measurement{2, -far, {1, 2, 3}, {0, 0, 0}},
                                    plan,
                                    cmd,
                                    Actuation{2, far, {1.0}},
                                    Actuation{2, now, {1.0}, Played::kCommand, -far},
                                    Actuation{2, now, {1.0}, static_cast<Played>(3), now},
                                    TimeSyncReply{1, 300, 200},
                                    TimeSyncReply{1, 0, kMaxStampSkewUs + 1},
                                    // found by the fuzzer: t3 − t2 overflowed int64
                                    TimeSyncReply{1, -6765814015194038270, 7205759405409697823}};
  for (const Payload& p : bad) {
    EXPECT_FALSE(dec.Decode(enc.Encode(p, now))) << "type " << int(TypeOf(p));
    EXPECT_EQ(dec.last_reject(), Reject::kBadField) << "type " << int(TypeOf(p));
  }
  EXPECT_EQ(dec.stats().accepted, 0u);
  plan.plan_start_us = now + kMaxStampSkewUs;
  cmd.start_us = now - kMaxStampSkewUs;
  const std::vector<Payload> good = {Truth{2, now - 1000, {1, 2, 3}, {0.5}},
                                     Truth{2, now, {1, 2, 3}, {0.5}, Played::kNeutral, far},
                                     plan, cmd,
                                     TimeSyncReply{now + 123'456'789, 200, 300},
                                     TimeSyncRequest{-far}};  // t1: the client's local time
  for (const Payload& p : good) {
    EXPECT_TRUE(dec.Decode(enc.Encode(p, now))) << "type " << int(TypeOf(p)) << ": "
                                                << ToString(dec.last_reject());
  }
}

TEST(WireTest, Crc32cMatchesTheStandardCheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(Crc32c({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}), 0xE3069283u);
}

// The tag is HMAC-SHA256 truncated to 16 bytes: RFC 4231's test case 2 (key
// "Jefe", which HMAC pads with zeros as our 32-byte keys are), each call
// on the reused context as the first, and a copy tags alike.
TEST(WireTest, SignerMatchesRfc4231AndAnswersAlikeOnEveryCallAndCopy) {
  Key key{};
  const std::string jefe = "Jefe", data = "what do ya want for nothing?";
  std::copy(jefe.begin(), jefe.end(), key.begin());
  const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(data.data()),
                                            data.size());
  const std::array<std::uint8_t, kTagSize> expected = {0x5b, 0xdc, 0xc1, 0x46, 0xbf, 0x60,
                                                       0x75, 0x4e, 0x6a, 0x04, 0x24, 0x26,
                                                       0x08, 0x95, 0x75, 0xc7};
  const Signer signer(key);
  EXPECT_EQ(signer.Tag(bytes), expected);
  EXPECT_NE(signer.Tag(bytes.first(bytes.size() - 1)), expected);
  EXPECT_EQ(signer.Tag(bytes), expected);  // the context restarts with its key
  Signer copy(signer);
  EXPECT_EQ(copy.Tag(bytes), expected);
  Signer other(TestKey(1));
  other = signer;
  EXPECT_EQ(other.Tag(bytes), expected);
}

TEST(WireTest, EncoderRefusesWhatDecodeWouldReject) {
  Encoder enc(1, 1);
  EXPECT_THROW(enc.Encode(Actuation{1, 0, {std::nan("")}}, 0), std::invalid_argument);
  EXPECT_THROW(enc.Encode(Truth{1, 0, std::vector<double>(9, 0.0), {}}, 0), std::invalid_argument);
  EXPECT_THROW(enc.Encode(Command{1, 0, 20000, 0, {}}, 0), std::invalid_argument);
  StatePlan ragged;  // 3 inputs at 2 a sample
  ragged.num_inputs = 2;
  ragged.inputs = {1.0f, 2.0f, 3.0f};
  EXPECT_THROW(enc.Encode(ragged, 0), std::invalid_argument);
  ragged.num_inputs = 0;  // inputs without a size
  EXPECT_THROW(enc.Encode(ragged, 0), std::invalid_argument);
  EXPECT_EQ(enc.next_sequence(), 1u);  // nothing was sent
}


// Recomputes the CRC of an unsigned datagram after a hand edit, so that the
// edit reaches the checks behind it.
void Reseal(std::vector<std::uint8_t>* d) {
  std::uint16_t payload = 0;
  std::memcpy(&payload, d->data() + 32, 2);
  const std::size_t body = kHeaderSize + payload;
  d->resize(body + kCrcSize);
  const std::uint32_t crc = Crc32c({d->data(), body});
  std::memcpy(d->data() + body, &crc, 4);
}

// A datagram built by hand around a raw payload (header fields settable).
std::vector<std::uint8_t> Raw(std::uint8_t type, const std::vector<std::uint8_t>& payload,
                              std::uint64_t sequence = 50, std::int64_t send_time = 10) {
  std::vector<std::uint8_t> d(kHeaderSize + payload.size() + kCrcSize, 0);
  const std::uint16_t magic = kMagic, sender = 1, size = static_cast<std::uint16_t>(payload.size());
  const std::uint64_t epoch = 1000;
  std::memcpy(d.data() + 0, &magic, 2);
  d[2] = kVersion;
  d[3] = type;
  std::memcpy(d.data() + 6, &sender, 2);
  std::memcpy(d.data() + 8, &epoch, 8);
  std::memcpy(d.data() + 16, &sequence, 8);
  std::memcpy(d.data() + 24, &send_time, 8);
  std::memcpy(d.data() + 32, &size, 2);
  std::copy(payload.begin(), payload.end(), d.begin() + kHeaderSize);
  Reseal(&d);
  return d;
}

template <class T>
void Append(std::vector<std::uint8_t>* v, T x) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&x);
  v->insert(v->end(), p, p + sizeof(T));
}

struct BadCase {
  const char* name;
  std::vector<std::uint8_t> datagram;
  Reject reason;
  bool truncated = false;
  bool signing = false;
};

std::vector<BadCase> BadDatagrams() {
  Encoder enc(1, 1000);
  // Sequence 50 onwards: the decoder under test has already seen 1..5 of
  // epoch 1000, so none of these would be a replay if it were well formed.
  for (int i = 0; i < 49; ++i) enc.Encode(Heartbeat{}, 0);
  const auto good = enc.Encode(Measurement{1, 5, {1, 2, 3}, {0, 0, 0}}, 10);
  auto edit = [&](std::function<void(std::vector<std::uint8_t>&)> f) {
    auto d = good;
    f(d);
    return d;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::uint8_t> measurement_nan, actuation_inf, truth_nine, cmd_zero_inputs,
      cmd_zero_dt, too_short_payload, extra_payload, huge_value, plan_zero_dt;
  Append<std::uint16_t>(&measurement_nan, 1);
  Append<std::int64_t>(&measurement_nan, 5);
  for (double x : {1.0, nan, 3.0, 0.0, 0.0, 0.0}) Append(&measurement_nan, x);
  Append<std::uint16_t>(&actuation_inf, 1);
  Append<std::int64_t>(&actuation_inf, 5);
  Append<std::uint8_t>(&actuation_inf, 2);
  Append(&actuation_inf, 1.0);
  Append(&actuation_inf, inf);
  Append<std::uint16_t>(&truth_nine, 1);
  Append<std::int64_t>(&truth_nine, 5);
  Append<std::uint8_t>(&truth_nine, 9);
  for (int i = 0; i < 9; ++i) Append(&truth_nine, 0.0);
  Append<std::uint8_t>(&truth_nine, 0);
  Append<std::uint16_t>(&cmd_zero_inputs, 1);
  Append<std::int64_t>(&cmd_zero_inputs, 5);
  Append<std::uint32_t>(&cmd_zero_inputs, 20000);
  Append<std::uint8_t>(&cmd_zero_inputs, 0);
  Append<std::uint8_t>(&cmd_zero_inputs, 0);
  Append<std::uint16_t>(&cmd_zero_dt, 1);
  Append<std::int64_t>(&cmd_zero_dt, 5);
  Append<std::uint32_t>(&cmd_zero_dt, 0);
  Append<std::uint8_t>(&cmd_zero_dt, 2);
  Append<std::uint8_t>(&cmd_zero_dt, 1);
  Append(&cmd_zero_dt, 1.0f);
  Append(&cmd_zero_dt, 1.0f);
  Append<std::int64_t>(&too_short_payload, 1);  // a TimeSyncReply needs three
  Append<std::int64_t>(&extra_payload, 1);      // a TimeBeacon needs one, not two
  Append<std::int64_t>(&extra_payload, 2);
  Append<std::uint16_t>(&huge_value, 1);
  Append<std::int64_t>(&huge_value, 5);
  Append<std::uint8_t>(&huge_value, 1);
  Append(&huge_value, 1e7);
  Append<std::uint16_t>(&plan_zero_dt, 1);
  Append<std::int64_t>(&plan_zero_dt, 5);
  Append<std::uint8_t>(&plan_zero_dt, 0);
  Append<std::int64_t>(&plan_zero_dt, 5);
  Append<std::uint32_t>(&plan_zero_dt, 0);  // dt 0 with samples
  Append<std::uint8_t>(&plan_zero_dt, 1);
  Append(&plan_zero_dt, 0.5f);
  Append(&plan_zero_dt, 0.5f);
  Append(&plan_zero_dt, 1.0f);
  Append<std::uint16_t>(&plan_zero_dt, 1);
  Append<std::uint8_t>(&plan_zero_dt, 0);
  Append<std::uint8_t>(&plan_zero_dt, 0);  // no inputs
  Append<std::uint8_t>(&plan_zero_dt, 0);
  // A plan whose input samples have no inputs each (num_inputs 0, 1 sample),
  // and one with 5 inputs a sample: both its inputs field's fault.
  std::vector<std::uint8_t> plan_inputs_unsized = plan_zero_dt, plan_five_inputs;
  std::memcpy(plan_inputs_unsized.data() + 2 + 8 + 1 + 8, "\x20\x4e\x00\x00", 4);  // dt 20 ms
  plan_inputs_unsized.back() = 1;
  Append(&plan_inputs_unsized, 0.5f);
  plan_five_inputs = plan_inputs_unsized;
  plan_five_inputs.resize(plan_five_inputs.size() - 6);
  Append<std::uint8_t>(&plan_five_inputs, 5);
  Append<std::uint8_t>(&plan_five_inputs, 1);
  for (int i = 0; i < 5; ++i) Append(&plan_five_inputs, 0.5f);

  Encoder signer(1, 1000, TestKey(1)), wrong_key(1, 1000, TestKey(2)), other(99, 1000);
  for (int i = 0; i < 49; ++i) signer.Encode(Heartbeat{}, 0), wrong_key.Encode(Heartbeat{}, 0);
  for (int i = 0; i < 49; ++i) other.Encode(Heartbeat{}, 0);
  const auto signed_good = signer.Encode(Heartbeat{1, 1}, 10);
  Encoder old_epoch(1, 999);
  Encoder dup(1, 1000);
  const auto dup4 = [&] {  // sequence 4, which the decoder has seen
    std::vector<std::uint8_t> d;
    for (int i = 0; i < 4; ++i) d = dup.Encode(Heartbeat{}, 0);
    return d;
  }();

  std::vector<BadCase> c;
  c.push_back({"empty", {}, Reject::kShort});
  c.push_back({"one byte", {0xC3}, Reject::kShort});
  c.push_back(
      {"header only", std::vector<std::uint8_t>(good.begin(), good.begin() + 36), Reject::kShort});
  c.push_back(
      {"39 bytes", std::vector<std::uint8_t>(good.begin(), good.begin() + 39), Reject::kShort});
  c.push_back({"kernel truncated", good, Reject::kTruncated, true});
  c.push_back({"oversize", std::vector<std::uint8_t>(kMaxDatagramSize + 1, 0), Reject::kOversize});
  c.push_back({"magic low", edit([](auto& d) { d[0] ^= 1; }), Reject::kBadMagic});
  c.push_back({"magic high", edit([](auto& d) { d[1] = 0; }), Reject::kBadMagic});
  c.push_back({"version 0", edit([](auto& d) { d[2] = 0; }), Reject::kBadVersion});
  c.push_back({"version 1 (before StatePlan inputs)", edit([](auto& d) { d[2] = 1; }), Reject::kBadVersion});
  c.push_back({"version 2 (before Truth names the Command played)", edit([](auto& d) { d[2] = 2; }),
               Reject::kBadVersion});
  c.push_back({"version 3 (before Actuation names the Command played)",
               edit([](auto& d) { d[2] = 3; }), Reject::kBadVersion});
  c.push_back({"version 5", edit([](auto& d) { d[2] = 5; }), Reject::kBadVersion});
  c.push_back({"unknown flag", edit([](auto& d) { d[4] = 2; }), Reject::kBadFlags});
  c.push_back({"reserved set", edit([](auto& d) { d[35] = 1; }), Reject::kBadFlags});
  c.push_back({"type 0", edit([](auto& d) { d[3] = 0; }), Reject::kUnknownType});
  c.push_back({"type 13", edit([](auto& d) { d[3] = 13; }), Reject::kUnknownType});
  c.push_back({"type 255", edit([](auto& d) { d[3] = 255; }), Reject::kUnknownType});
  c.push_back({"payload size + 1", edit([](auto& d) { d[32] += 1; }), Reject::kLengthMismatch});
  c.push_back({"payload size - 1", edit([](auto& d) { d[32] -= 1; }), Reject::kLengthMismatch});
  c.push_back({"trailing byte", edit([](auto& d) { d.push_back(0); }), Reject::kLengthMismatch});
  c.push_back({"last byte cut", edit([](auto& d) { d.pop_back(); }), Reject::kLengthMismatch});
  c.push_back({"payload bit flip", edit([](auto& d) { d[40] ^= 0x10; }), Reject::kBadCrc});
  c.push_back({"crc bit flip", edit([](auto& d) { d.back() ^= 0x80; }), Reject::kBadCrc});
  c.push_back({"sequence bit flip", edit([](auto& d) { d[16] ^= 1; }), Reject::kBadCrc});
  c.push_back({"sender bit flip", edit([](auto& d) { d[6] ^= 4; }), Reject::kBadCrc});
  c.push_back({"unsigned to signing receiver", good, Reject::kMissingTag, false, true});
  c.push_back({"tag bit flip",
               [&] {
                 auto d = signed_good;
                 d.back() ^= 1;
                 return d;
               }(),
               Reject::kBadTag, false, true});
  c.push_back({"wrong key", wrong_key.Encode(Heartbeat{1, 1}, 10), Reject::kBadTag, false, true});
  c.push_back({"forged payload, CRC fixed",
               [&] {
                 auto d = signed_good;
                 d[kHeaderSize] ^= 1;  // role byte
                 const std::uint32_t crc = Crc32c({d.data(), kHeaderSize + 2});
                 std::memcpy(d.data() + kHeaderSize + 2, &crc, 4);
                 return d;
               }(),
               Reject::kBadTag, false, true});
  c.push_back({"signed to unsigned receiver", signed_good, Reject::kUnexpectedTag});
  c.push_back({"unknown sender", other.Encode(Heartbeat{}, 10), Reject::kUnknownSender});
  c.push_back({"exact duplicate", dup4, Reject::kReplay});
  c.push_back({"earlier epoch", old_epoch.Encode(Heartbeat{}, 10), Reject::kReplay});
  c.push_back({"NaN pose", Raw(5, measurement_nan), Reject::kBadField});
  c.push_back({"Inf voltage", Raw(8, actuation_inf), Reject::kBadField});
  c.push_back({"9 state entries", Raw(4, truth_nine), Reject::kBadField});
  c.push_back({"command with 0 inputs", Raw(7, cmd_zero_inputs), Reject::kBadField});
  c.push_back({"command dt 0", Raw(7, cmd_zero_dt), Reject::kBadField});
  c.push_back({"plan dt 0", Raw(6, plan_zero_dt), Reject::kBadField});
  c.push_back({"plan input samples of 0 inputs", Raw(6, plan_inputs_unsized), Reject::kBadField});
  c.push_back({"plan with 5 inputs a sample", Raw(6, plan_five_inputs), Reject::kBadField});
  c.push_back({"payload too short for its type", Raw(3, too_short_payload), Reject::kBadField});
  c.push_back({"payload too long for its type", Raw(1, extra_payload), Reject::kBadField});
  c.push_back({"value beyond 1e6", Raw(8, huge_value), Reject::kBadField});
  c.push_back(
      {"send time beyond 100 years", Raw(9, {1, 0}, 50, -kMaxSendTimeUs - 1), Reject::kBadField});
  return c;
}

TEST(WireTest, NodeStatusWithAnUnknownNeighbourStateIsRejected) {
  Encoder enc(1, 1);
  NodeStatus st{3, 10, 1.0f, 1, 0, 0, 0, 0, 5.0f, 0.1f, 2.0f, {{2, 4, 1.0f}}};
  EXPECT_THROW(enc.Encode(st, 10), std::invalid_argument);  // 4 is no NeighbourState
  st.neighbours[0].state = 3;
  std::vector<std::uint8_t> d = enc.Encode(st, 10);
  // The last neighbour's state byte sits before its 4-byte age, at the
  // payload's end: make it 4 behind a valid CRC.
  std::uint16_t payload = 0;
  std::memcpy(&payload, d.data() + 32, 2);
  d[kHeaderSize + payload - 5] = 4;
  Reseal(&d);
  Decoder dec;
  EXPECT_FALSE(dec.Decode(d));
  EXPECT_EQ(dec.last_reject(), Reject::kBadField);
}

TEST(WireTest, RejectsEachBadDatagramForItsReasonWithoutChangingState) {
  const auto cases = BadDatagrams();
  ASSERT_GE(cases.size(), 30u);
  std::array<bool, kRejectReasons> covered{};
  for (const BadCase& bad : cases) {
    std::optional<Key> key;
    if (bad.signing) key = TestKey(1);
    Decoder dec({key, {1, 2}});
    // Sender 1 has sent 1..5 of epoch 1000.
    Encoder enc(1, 1000, key);
    std::vector<std::vector<std::uint8_t>> sent;
    for (int i = 0; i < 6; ++i) sent.push_back(enc.Encode(Heartbeat{}, 0));
    for (int i : {0, 1, 2, 3, 5}) ASSERT_TRUE(dec.Decode(sent[i]));  // all but sequence 5 of 6
    const DecodeStats before = dec.stats();
    EXPECT_FALSE(dec.Decode(bad.datagram, bad.truncated)) << bad.name;
    EXPECT_EQ(dec.last_reject(), bad.reason) << bad.name << ": got " << ToString(dec.last_reject());
    EXPECT_EQ(dec.stats()[bad.reason], before[bad.reason] + 1) << bad.name;
    EXPECT_EQ(dec.stats().total_rejected(), before.total_rejected() + 1) << bad.name;
    EXPECT_EQ(dec.stats().accepted, before.accepted) << bad.name;
    // No state change: sequence 5 (never seen, inside the window) still goes
    // through, and a repeat of sequence 6 is still a replay.
    EXPECT_TRUE(dec.Decode(sent[4])) << bad.name << ": " << ToString(dec.last_reject());
    EXPECT_FALSE(dec.Decode(sent[5])) << bad.name;
    covered[static_cast<int>(bad.reason)] = true;
  }
  for (int r = 0; r < kRejectReasons; ++r) {
    EXPECT_TRUE(covered[r]) << "no case for " << ToString(static_cast<Reject>(r));
  }
}

TEST(WireTest, ReplayWindowAcceptsReorderingAndRejectsDuplicatesAndOldPackets) {
  const Key key = TestKey(3);
  Encoder enc(1, 5000, key);
  Decoder dec({key, {}});
  std::vector<std::vector<std::uint8_t>> d;
  for (int i = 0; i < 200; ++i) d.push_back(enc.Encode(Ping{std::uint32_t(i), i}, i));
  ASSERT_TRUE(dec.Decode(d[100]));  // sequence 101
  // Reordered within the window: accepted once each.
  for (int i : {99, 70, 38, 100 - 63}) {
    EXPECT_TRUE(dec.Decode(d[i])) << i;
    EXPECT_FALSE(dec.Decode(d[i])) << "duplicate " << i;
  }
  // Older than the 64-deep window: rejected.
  EXPECT_FALSE(dec.Decode(d[100 - 64]));
  EXPECT_FALSE(dec.Decode(d[0]));
  EXPECT_EQ(dec.last_reject(), Reject::kReplay);
  // Jumping ahead moves the window.
  EXPECT_TRUE(dec.Decode(d[199]));
  EXPECT_FALSE(dec.Decode(d[130]));
  EXPECT_TRUE(dec.Decode(d[150]));
}

TEST(WireTest, SenderRestartIsAcceptedAndItsOldPacketsStayRejected) {
  const Key key = TestKey(4);
  Decoder dec({key, {}});
  Encoder before_restart(1, 1000, key);
  std::vector<std::vector<std::uint8_t>> old;
  for (int i = 0; i < 10; ++i) old.push_back(before_restart.Encode(Heartbeat{}, i));
  for (const auto& d : old) ASSERT_TRUE(dec.Decode(d));
  // The restarted sender counts from 1 again, with a later epoch.
  Encoder after_restart(1, 2000, key);
  EXPECT_TRUE(dec.Decode(after_restart.Encode(Heartbeat{}, 20)));
  EXPECT_TRUE(dec.Decode(after_restart.Encode(Heartbeat{}, 21)));
  for (const auto& d : old) {
    EXPECT_FALSE(dec.Decode(d));
    EXPECT_EQ(dec.last_reject(), Reject::kReplay);
  }
  // The epoch is signed: rewriting it to look new (and fixing the CRC) breaks
  // the tag.
  auto forged = old[3];
  forged[15] = 0x7F;
  const std::size_t body = forged.size() - kCrcSize - kTagSize;
  const std::uint32_t crc = Crc32c({forged.data(), body});
  std::memcpy(forged.data() + body, &crc, 4);
  EXPECT_FALSE(dec.Decode(forged));
  EXPECT_EQ(dec.last_reject(), Reject::kBadTag);
}

// Unsigned, anyone can claim a sender's id. A datagram with sender 1's id
// and a huge epoch from another address must not lock the real sender 1 out:
// the replay window is kept per sender and source address.
TEST(WireTest, AnotherAddressClaimingASendersIdCannotLockItOut) {
  Decoder dec;
  const std::uint64_t real = (std::uint64_t{0x7F000001} << 16) | 9100;  // 127.0.0.1:9100
  const std::uint64_t forger = (std::uint64_t{0x7F000001} << 16) | 9999;
  Encoder sender(1, 1000), impostor(1, ~std::uint64_t{0} >> 1);
  ASSERT_TRUE(dec.Decode(sender.Encode(Heartbeat{}, 1), false, real));
  EXPECT_TRUE(dec.Decode(impostor.Encode(Heartbeat{}, 2), false, forger));
  EXPECT_TRUE(dec.Decode(sender.Encode(Heartbeat{}, 3), false, real));
  // From the same address, a later epoch is a restart (only signing tells
  // a forged one apart): the old epoch is then a replay.
  EXPECT_TRUE(dec.Decode(impostor.Encode(Heartbeat{}, 4), false, real));
  EXPECT_FALSE(dec.Decode(sender.Encode(Heartbeat{}, 5), false, real));
  EXPECT_EQ(dec.last_reject(), Reject::kReplay);
}

TEST(WireTest, LoadsAKeyFileAndNamesTheProblemWithABadOne) {
  const auto dir = std::filesystem::temp_directory_path() / "drhc_wire_test";
  std::filesystem::create_directories(dir);
  const auto good = dir / "good.key", bad = dir / "bad.key", short_key = dir / "short.key";
  std::ofstream(good) << "000102030405060708090a0b0c0d0e0f\n101112131415161718191a1b1c1d1e1f\n";
  std::ofstream(bad) << std::string(63, '0') << "g";
  std::ofstream(short_key) << "abcd";
  const Key k = LoadKeyFile(good.string());
  EXPECT_EQ(k[0], 0x00);
  EXPECT_EQ(k[31], 0x1f);
  try {
    LoadKeyFile(bad.string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.key"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'g'"), std::string::npos);
  }
  EXPECT_THROW(LoadKeyFile(short_key.string()), std::runtime_error);
  EXPECT_THROW(LoadKeyFile((dir / "missing.key").string()), std::runtime_error);
  // A key file is read up to a size limit: 1 MB (a mistyped path to a log,
  // say) is refused unread.
  const auto huge = dir / "huge.key";
  std::ofstream(huge) << std::string(1 << 20, 'a');
  try {
    LoadKeyFile(huge.string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("longer than 4096 bytes"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(WireTest, DecodesTheCommittedFuzzSeedCorpus) {
  // Every seed is a valid datagram (see tests/fuzz/make_corpus.cc): the plain
  // decoder takes the unsigned ones, the keyed one (all-zero key) the signed.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(DRHC_CORPUS_DIR)) {
    std::ifstream f(entry.path(), std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)),
                                          std::istreambuf_iterator<char>());
    const bool is_signed = entry.path().filename().string().find("_signed") != std::string::npos;
    Decoder plain, keyed({Key{}, {}});
    EXPECT_EQ(plain.Decode(bytes).has_value(), !is_signed) << entry.path();
    EXPECT_EQ(keyed.Decode(bytes).has_value(), is_signed) << entry.path();
    // And every prefix of it is rejected, never trusted.
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      EXPECT_FALSE(plain.Decode(std::span(bytes).first(n))) << entry.path() << " prefix " << n;
    }
    ++files;
  }
  EXPECT_EQ(files, 24);
}

}  // namespace
}  // namespace drhc::wire
