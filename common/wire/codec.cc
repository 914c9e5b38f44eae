#include "common/wire/codec.h"

#include <openssl/core_names.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/params.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace drhc::wire {
namespace {

static_assert(std::endian::native == std::endian::little, "the codec assumes a little-endian host");

class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>* out) : out_(out) {}
  template <class T>
  void Put(T v) {
    const std::size_t at = out_->size();
    out_->resize(at + sizeof(T));
    std::memcpy(out_->data() + at, &v, sizeof(T));
  }
  void Count(std::size_t n, std::size_t max, const char* what) {
    if (n > max) throw std::invalid_argument(std::string(what) + " has too many entries");
    Put<std::uint8_t>(static_cast<std::uint8_t>(n));
  }
  template <class T>  // double or float
  void Number(T v) {
    if (!std::isfinite(v) || std::abs(v) > kMaxMagnitude) {
      throw std::invalid_argument("non-finite or out-of-range number in a message");
    }
    Put(v);
  }

 private:
  std::vector<std::uint8_t>* out_;
};

// Reads fields in order; any overrun or bad number marks the reader failed.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  template <class T>
  T Get() {
    T v{};
    if (pos_ + sizeof(T) > in_.size()) {
      ok_ = false;
      return v;
    }
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  T Number() {
    const T v = Get<T>();
    if (!std::isfinite(v) || std::abs(v) > kMaxMagnitude) ok_ = false;
    return v;
  }
  std::size_t Count(std::size_t max) {
    const std::size_t n = Get<std::uint8_t>();
    if (n > max) ok_ = false;
    return ok_ ? n : 0;
  }
  bool ok() const { return ok_; }
  bool done() const { return ok_ && pos_ == in_.size(); }
  void Require(bool condition) { ok_ = ok_ && condition; }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

void PutVector(Writer& w, const std::vector<double>& v, std::size_t max, const char* what) {
  w.Count(v.size(), max, what);
  for (double x : v) w.Number(x);
}

std::vector<double> GetVector(Reader& r, std::size_t max) {
  std::vector<double> v(r.Count(max));
  for (double& x : v) x = r.Number<double>();
  return v;
}

// What a Truth's or an Actuation's inputs came from: one of the three kinds.
Played GetPlayed(Reader& r) {
  const std::uint8_t played = r.Get<std::uint8_t>();
  r.Require(played <= static_cast<std::uint8_t>(Played::kCommand));
  return r.ok() ? static_cast<Played>(played) : Played::kUnknown;
}

void PutPayload(Writer& w, const Payload& payload) {
  std::visit(
      [&w](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, TimeBeacon>) {
          w.Put(m.master_time_us);
        } else if constexpr (std::is_same_v<T, TimeSyncRequest>) {
          w.Put(m.t1_us);
        } else if constexpr (std::is_same_v<T, TimeSyncReply>) {
          w.Put(m.t1_us), w.Put(m.t2_us), w.Put(m.t3_us);
        } else if constexpr (std::is_same_v<T, Truth>) {
          w.Put(m.vehicle), w.Put(m.time_us);
          PutVector(w, m.state, kMaxStateSize, "Truth.state");
          PutVector(w, m.input, kMaxInputSize, "Truth.input");
          w.Put(static_cast<std::uint8_t>(m.played)), w.Put(m.command_start_us);
        } else if constexpr (std::is_same_v<T, Measurement>) {
          w.Put(m.vehicle), w.Put(m.capture_time_us);
          for (double x : m.pose) w.Number(x);
          for (double x : m.velocity) w.Number(x);
        } else if constexpr (std::is_same_v<T, StatePlan>) {
          w.Put(m.vehicle), w.Put(m.state_time_us);
          PutVector(w, m.state, kMaxStateSize, "StatePlan.state");
          w.Put(m.plan_start_us), w.Put(m.plan_dt_us);
          w.Count(m.positions.size(), kMaxPlanSamples, "StatePlan.positions");
          for (const auto& p : m.positions) w.Number(p[0]), w.Number(p[1]);
          w.Number(m.solve_ms), w.Put(m.iterations), w.Put(m.status);
          if (m.num_inputs > kMaxInputSize ||
              (m.num_inputs == 0 ? !m.inputs.empty() : m.inputs.size() % m.num_inputs != 0)) {
            throw std::invalid_argument("StatePlan needs 0..4 inputs per sample");
          }
          w.Put(m.num_inputs);
          w.Count(m.num_inputs ? m.inputs.size() / m.num_inputs : 0, kMaxPlanSamples,
                  "StatePlan.inputs");
          for (float x : m.inputs) w.Number(x);
        } else if constexpr (std::is_same_v<T, Command>) {
          if (m.num_inputs < 1 || m.num_inputs > kMaxInputSize || m.inputs.size() % m.num_inputs) {
            throw std::invalid_argument("Command needs 1..4 inputs per sample");
          }
          if (m.dt_us == 0) throw std::invalid_argument("Command needs dt_us > 0");
          w.Put(m.vehicle), w.Put(m.start_us), w.Put(m.dt_us), w.Put(m.num_inputs);
          w.Count(m.inputs.size() / m.num_inputs, kMaxPlanSamples, "Command.inputs");
          for (float x : m.inputs) w.Number(x);
        } else if constexpr (std::is_same_v<T, Actuation>) {
          w.Put(m.vehicle), w.Put(m.time_us);
          PutVector(w, m.voltages, kMaxInputSize, "Actuation.voltages");
          w.Put(static_cast<std::uint8_t>(m.played)), w.Put(m.command_start_us);
        } else if constexpr (std::is_same_v<T, Heartbeat>) {
          w.Put(m.role), w.Put(m.health);
        } else if constexpr (std::is_same_v<T, Ping>) {
          w.Put(m.id), w.Put(m.sent_us);
        } else if constexpr (std::is_same_v<T, Pong>) {
          w.Put(m.id), w.Put(m.ping_sent_us), w.Put(m.pong_sent_us);
        } else if constexpr (std::is_same_v<T, NodeStatus>) {
          w.Put(m.vehicle), w.Put(m.step_us);
          w.Number(m.solve_ms), w.Put(m.iterations), w.Put(m.status), w.Put(m.flags);
          w.Put(m.missed), w.Put(m.fallbacks);
          w.Number(m.measurement_age_ms), w.Number(m.comm_delay_ms), w.Number(m.sync_error_us);
          w.Count(m.neighbours.size(), kMaxStatusNeighbours, "NodeStatus.neighbours");
          for (const NeighbourStatus& n : m.neighbours) {
            if (n.state > 3) throw std::invalid_argument("NodeStatus neighbour state above 3");
            w.Put(n.vehicle), w.Put(n.state), w.Number(n.age_ms);
          }
        }
      },
      payload);
}

// Parses a payload of the given type; nullopt when malformed.
std::optional<Payload> GetPayload(MessageType type, std::span<const std::uint8_t> bytes) {
  Reader r(bytes);
  Payload out;
  switch (type) {
    case MessageType::kTimeBeacon:
      out = TimeBeacon{r.Get<std::int64_t>()};
      break;
    case MessageType::kTimeSyncRequest:
      out = TimeSyncRequest{r.Get<std::int64_t>()};
      break;
    case MessageType::kTimeSyncReply: {
      TimeSyncReply m;
      m.t1_us = r.Get<std::int64_t>();
      m.t2_us = r.Get<std::int64_t>();
      m.t3_us = r.Get<std::int64_t>();
      out = std::move(m);
      break;
    }
    case MessageType::kTruth: {
      Truth m;
      m.vehicle = r.Get<std::uint16_t>();
      m.time_us = r.Get<std::int64_t>();
      m.state = GetVector(r, kMaxStateSize);
      m.input = GetVector(r, kMaxInputSize);
      m.played = GetPlayed(r);
      m.command_start_us = r.Get<std::int64_t>();
      out = std::move(m);
      break;
    }
    case MessageType::kMeasurement: {
      Measurement m;
      m.vehicle = r.Get<std::uint16_t>();
      m.capture_time_us = r.Get<std::int64_t>();
      for (double& x : m.pose) x = r.Number<double>();
      for (double& x : m.velocity) x = r.Number<double>();
      out = std::move(m);
      break;
    }
    case MessageType::kStatePlan: {
      StatePlan m;
      m.vehicle = r.Get<std::uint16_t>();
      m.state_time_us = r.Get<std::int64_t>();
      m.state = GetVector(r, kMaxStateSize);
      m.plan_start_us = r.Get<std::int64_t>();
      m.plan_dt_us = r.Get<std::uint32_t>();
      m.positions.resize(r.Count(kMaxPlanSamples));
      for (auto& p : m.positions) p = {r.Number<float>(), r.Number<float>()};
      r.Require(m.positions.empty() || m.plan_dt_us > 0);
      m.solve_ms = r.Number<float>();
      m.iterations = r.Get<std::uint16_t>();
      m.status = r.Get<std::uint8_t>();
      m.num_inputs = r.Get<std::uint8_t>();
      r.Require(m.num_inputs <= kMaxInputSize);
      const std::size_t input_samples = r.Count(kMaxPlanSamples);
      r.Require(m.num_inputs > 0 || input_samples == 0);
      if (r.ok()) m.inputs.resize(input_samples * m.num_inputs);
      for (float& x : m.inputs) x = r.Number<float>();
      out = std::move(m);
      break;
    }
    case MessageType::kCommand: {
      Command m;
      m.vehicle = r.Get<std::uint16_t>();
      m.start_us = r.Get<std::int64_t>();
      m.dt_us = r.Get<std::uint32_t>();
      m.num_inputs = r.Get<std::uint8_t>();
      r.Require(m.num_inputs >= 1 && m.num_inputs <= kMaxInputSize && m.dt_us > 0);
      const std::size_t samples = r.Count(kMaxPlanSamples);
      if (r.ok()) m.inputs.resize(samples * m.num_inputs);
      for (float& x : m.inputs) x = r.Number<float>();
      out = std::move(m);
      break;
    }
    case MessageType::kActuation: {
      Actuation m;
      m.vehicle = r.Get<std::uint16_t>();
      m.time_us = r.Get<std::int64_t>();
      m.voltages = GetVector(r, kMaxInputSize);
      m.played = GetPlayed(r);
      m.command_start_us = r.Get<std::int64_t>();
      out = std::move(m);
      break;
    }
    case MessageType::kHeartbeat: {
      Heartbeat m;
      m.role = r.Get<std::uint8_t>();
      m.health = r.Get<std::uint8_t>();
      out = std::move(m);
      break;
    }
    case MessageType::kPing: {
      Ping m;
      m.id = r.Get<std::uint32_t>();
      m.sent_us = r.Get<std::int64_t>();
      out = std::move(m);
      break;
    }
    case MessageType::kPong: {
      Pong m;
      m.id = r.Get<std::uint32_t>();
      m.ping_sent_us = r.Get<std::int64_t>();
      m.pong_sent_us = r.Get<std::int64_t>();
      out = std::move(m);
      break;
    }
    case MessageType::kNodeStatus: {
      NodeStatus m;
      m.vehicle = r.Get<std::uint16_t>();
      m.step_us = r.Get<std::int64_t>();
      m.solve_ms = r.Number<float>();
      m.iterations = r.Get<std::uint16_t>();
      m.status = r.Get<std::uint8_t>();
      m.flags = r.Get<std::uint8_t>();
      m.missed = r.Get<std::uint32_t>();
      m.fallbacks = r.Get<std::uint32_t>();
      m.measurement_age_ms = r.Number<float>();
      m.comm_delay_ms = r.Number<float>();
      m.sync_error_us = r.Number<float>();
      m.neighbours.resize(r.Count(kMaxStatusNeighbours));
      for (NeighbourStatus& n : m.neighbours) {
        n.vehicle = r.Get<std::uint16_t>();
        n.state = r.Get<std::uint8_t>();
        n.age_ms = r.Number<float>();
        r.Require(n.state <= 3);
      }
      out = std::move(m);
      break;
    }
  }
  if (!r.done()) return std::nullopt;
  return out;
}

bool KnownType(std::uint8_t t) {
  return t >= static_cast<std::uint8_t>(MessageType::kTimeBeacon) &&
         t <= static_cast<std::uint8_t>(MessageType::kNodeStatus);
}

template <class T>
T Read(std::span<const std::uint8_t> d, std::size_t at) {
  T v;
  std::memcpy(&v, d.data() + at, sizeof(T));
  return v;
}

}  // namespace

void Signer::Free::operator()(evp_mac_ctx_st* ctx) const { EVP_MAC_CTX_free(ctx); }

Signer::Signer(const Key& key) {
  // The algorithm is fetched once per process; the key once per Signer.
  static EVP_MAC* const hmac = EVP_MAC_fetch(nullptr, "HMAC", nullptr);
  if (hmac) ctx_.reset(EVP_MAC_CTX_new(hmac));
  char digest[] = "SHA256";
  const OSSL_PARAM params[] = {OSSL_PARAM_construct_utf8_string(OSSL_MAC_PARAM_DIGEST, digest, 0),
                               OSSL_PARAM_construct_end()};
  if (!ctx_ || EVP_MAC_init(ctx_.get(), key.data(), key.size(), params) != 1) {
    throw std::runtime_error("wire: OpenSSL could not key HMAC-SHA256");
  }
}

Signer::Signer(const Signer& other) : ctx_(EVP_MAC_CTX_dup(other.ctx_.get())) {
  if (!ctx_) throw std::runtime_error("wire: OpenSSL could not copy an HMAC context");
}

Signer& Signer::operator=(const Signer& other) {
  if (this != &other) *this = Signer(other);
  return *this;
}

std::array<std::uint8_t, kTagSize> Signer::Tag(std::span<const std::uint8_t> data) const {
  std::array<std::uint8_t, EVP_MAX_MD_SIZE> mac{};
  std::size_t len = 0;
  // A null key restarts the context with the key it already holds.
  if (EVP_MAC_init(ctx_.get(), nullptr, 0, nullptr) != 1 ||
      EVP_MAC_update(ctx_.get(), data.data(), data.size()) != 1 ||
      EVP_MAC_final(ctx_.get(), mac.data(), &len, mac.size()) != 1 || len < kTagSize) {
    throw std::runtime_error("wire: HMAC-SHA256 failed");
  }
  std::array<std::uint8_t, kTagSize> tag{};
  std::copy_n(mac.begin(), kTagSize, tag.begin());
  return tag;
}

std::uint32_t Crc32c(std::span<const std::uint8_t> data) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::uint8_t b : data) crc = table[(crc ^ b) & 0xFF] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

Key LoadKeyFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("key file " + path + ": cannot be read");
  // 64 hex digits and some white space: anything much longer is not a key
  // file (and is not read into memory whole).
  constexpr std::size_t kMaxKeyFileBytes = 4096;
  std::string text(kMaxKeyFileBytes + 1, '\0');
  f.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(f.gcount()));
  if (text.size() > kMaxKeyFileBytes) {
    throw std::runtime_error("key file " + path + ": longer than " +
                             std::to_string(kMaxKeyFileBytes) + " bytes, not a key file");
  }
  std::string hex;
  for (char c : text) {
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    if (!std::isxdigit(static_cast<unsigned char>(c))) {
      throw std::runtime_error("key file " + path + ": '" + std::string(1, c) +
                               "' is not a hexadecimal digit");
    }
    hex.push_back(c);
  }
  Key key{};
  if (hex.size() != 2 * key.size()) {
    throw std::runtime_error("key file " + path + ": needs 64 hexadecimal digits, has " +
                             std::to_string(hex.size()));
  }
  for (std::size_t i = 0; i < key.size(); ++i) {
    key[i] = static_cast<std::uint8_t>(std::stoul(hex.substr(2 * i, 2), nullptr, 16));
  }
  return key;
}

std::size_t DatagramSize(const Payload& payload) {
  std::vector<std::uint8_t> bytes;
  Writer w(&bytes);
  PutPayload(w, payload);
  return kHeaderSize + bytes.size() + kCrcSize;
}

bool TimesPlausible(const Payload& payload, std::int64_t send_time_us) {
  const auto near = [&](std::int64_t t) {
    return t >= send_time_us - kMaxStampSkewUs && t <= send_time_us + kMaxStampSkewUs;
  };
  if (const auto* m = std::get_if<Truth>(&payload)) {
    return near(m->time_us) && (m->played != Played::kCommand || near(m->command_start_us));
  }
  if (const auto* m = std::get_if<Measurement>(&payload)) return near(m->capture_time_us);
  if (const auto* m = std::get_if<StatePlan>(&payload)) {
    return near(m->state_time_us) && near(m->plan_start_us);
  }
  if (const auto* m = std::get_if<Command>(&payload)) return near(m->start_us);
  if (const auto* m = std::get_if<Actuation>(&payload)) {
    return near(m->time_us) && (m->played != Played::kCommand || near(m->command_start_us));
  }
  if (const auto* m = std::get_if<NodeStatus>(&payload)) return near(m->step_us);
  if (const auto* m = std::get_if<TimeSyncReply>(&payload)) {
    // The master's receive and send times: in order, the turnaround short.
    // (Unsigned: t3 − t2 of any two int64 values must not overflow.)
    return m->t3_us >= m->t2_us &&
           static_cast<std::uint64_t>(m->t3_us) - static_cast<std::uint64_t>(m->t2_us) <=
               static_cast<std::uint64_t>(kMaxStampSkewUs);
  }
  return true;  // t1 of a request is the client's local time; beacons, pings
}

std::string_view ToString(Reject r) {
  switch (r) {
    case Reject::kTruncated:
      return "truncated";
    case Reject::kShort:
      return "short";
    case Reject::kOversize:
      return "oversize";
    case Reject::kBadMagic:
      return "bad_magic";
    case Reject::kBadVersion:
      return "bad_version";
    case Reject::kBadFlags:
      return "bad_flags";
    case Reject::kUnknownType:
      return "unknown_type";
    case Reject::kLengthMismatch:
      return "length_mismatch";
    case Reject::kBadCrc:
      return "bad_crc";
    case Reject::kMissingTag:
      return "missing_tag";
    case Reject::kBadTag:
      return "bad_tag";
    case Reject::kUnexpectedTag:
      return "unexpected_tag";
    case Reject::kUnknownSender:
      return "unknown_sender";
    case Reject::kReplay:
      return "replay";
    case Reject::kBadField:
      return "bad_field";
  }
  return "unknown";
}

std::uint64_t DecodeStats::total_rejected() const {
  std::uint64_t n = 0;
  for (std::uint64_t r : rejected) n += r;
  return n;
}

Encoder::Encoder(std::uint16_t sender, std::uint64_t epoch, std::optional<Key> key)
    : sender_(sender), epoch_(epoch) {
  if (key) signer_.emplace(*key);
}

std::vector<std::uint8_t> Encoder::Encode(const Payload& payload, std::int64_t send_time_us) {
  std::vector<std::uint8_t> body;
  Writer pw(&body);
  PutPayload(pw, payload);
  std::vector<std::uint8_t> out;
  out.reserve(kHeaderSize + body.size() + kCrcSize + kTagSize);
  Writer w(&out);
  w.Put(kMagic);
  w.Put(kVersion);
  w.Put(static_cast<std::uint8_t>(TypeOf(payload)));
  w.Put<std::uint16_t>(signer_ ? kFlagSigned : 0);
  w.Put(sender_);
  w.Put(epoch_);
  w.Put(sequence_ + 1);
  w.Put(send_time_us);
  w.Put(static_cast<std::uint16_t>(body.size()));
  w.Put<std::uint16_t>(0);
  const std::size_t at = out.size();
  out.resize(at + body.size());
  if (!body.empty()) std::memcpy(out.data() + at, body.data(), body.size());
  w.Put(Crc32c(out));
  if (signer_) w.Put(signer_->Tag(out));
  ++sequence_;  // only once the datagram exists
  return out;
}

Decoder::Decoder(DecoderConfig config) : config_(std::move(config)) {
  if (config_.key) signer_.emplace(*config_.key);
}

std::optional<Message> Decoder::Fail(Reject r) {
  last_reject_ = r;
  ++stats_.rejected[static_cast<int>(r)];
  return std::nullopt;
}

std::uint16_t ClaimedSender(std::span<const std::uint8_t> d) {
  return d.size() >= 8 ? Read<std::uint16_t>(d, 6) : 0;
}

std::optional<Message> Decoder::Decode(std::span<const std::uint8_t> d, bool truncated,
                                       std::uint64_t source) {
  if (truncated) return Fail(Reject::kTruncated);
  if (d.size() < kHeaderSize + kCrcSize) return Fail(Reject::kShort);
  if (d.size() > kMaxDatagramSize) return Fail(Reject::kOversize);
  if (Read<std::uint16_t>(d, 0) != kMagic) return Fail(Reject::kBadMagic);
  if (Read<std::uint8_t>(d, 2) != kVersion) return Fail(Reject::kBadVersion);
  const std::uint8_t type = Read<std::uint8_t>(d, 3);
  Header h;
  h.flags = Read<std::uint16_t>(d, 4);
  if ((h.flags & ~kFlagSigned) != 0 || Read<std::uint16_t>(d, 34) != 0) {
    return Fail(Reject::kBadFlags);
  }
  if (!KnownType(type)) return Fail(Reject::kUnknownType);
  h.type = static_cast<MessageType>(type);
  h.sender = Read<std::uint16_t>(d, 6);
  h.epoch = Read<std::uint64_t>(d, 8);
  h.sequence = Read<std::uint64_t>(d, 16);
  h.send_time_us = Read<std::int64_t>(d, 24);
  h.payload_size = Read<std::uint16_t>(d, 32);
  const bool is_signed = (h.flags & kFlagSigned) != 0;
  const std::size_t body_end = kHeaderSize + h.payload_size;
  if (d.size() != body_end + kCrcSize + (is_signed ? kTagSize : 0)) {
    return Fail(Reject::kLengthMismatch);
  }
  if (Crc32c(d.first(body_end)) != Read<std::uint32_t>(d, body_end)) return Fail(Reject::kBadCrc);
  if (signer_) {  // config_.key's
    if (!is_signed) return Fail(Reject::kMissingTag);
    const auto tag = signer_->Tag(d.first(body_end + kCrcSize));
    if (CRYPTO_memcmp(tag.data(), d.data() + body_end + kCrcSize, kTagSize) != 0) {
      return Fail(Reject::kBadTag);
    }
  } else if (is_signed) {
    return Fail(Reject::kUnexpectedTag);
  }
  if (!config_.known_senders.empty() &&
      std::find(config_.known_senders.begin(), config_.known_senders.end(), h.sender) ==
          config_.known_senders.end()) {
    return Fail(Reject::kUnknownSender);
  }
  const std::uint64_t key = (source << 16) | h.sender;
  if (IsReplay(h, key)) return Fail(Reject::kReplay);
  std::optional<Payload> payload = GetPayload(h.type, d.subspan(kHeaderSize, h.payload_size));
  // Send times are global µs and negative before the experiment's zero
  // (clock_master --zero-in); beyond ±kMaxSendTimeUs they are garbage.
  if (!payload || h.send_time_us < -kMaxSendTimeUs || h.send_time_us > kMaxSendTimeUs ||
      !TimesPlausible(*payload, h.send_time_us)) {
    return Fail(Reject::kBadField);
  }
  Commit(h, key);
  ++stats_.accepted;
  return Message{h, std::move(*payload)};
}

bool Decoder::IsReplay(const Header& h, std::uint64_t key) const {
  const auto it = windows_.find(key);
  if (it == windows_.end()) return false;
  const Window& w = it->second;
  if (h.epoch != w.epoch) return h.epoch < w.epoch;  // later epoch: a restart
  if (h.sequence > w.highest) return false;
  const std::uint64_t age = w.highest - h.sequence;
  return age >= kReplayWindow || ((w.seen >> age) & 1u) != 0;
}

void Decoder::Commit(const Header& h, std::uint64_t key) {
  auto [it, fresh] = windows_.try_emplace(key);
  Window& w = it->second;
  if (fresh || h.epoch > w.epoch) {
    w = Window{h.epoch, h.sequence, 1u};
    return;
  }
  if (h.sequence > w.highest) {
    const std::uint64_t shift = h.sequence - w.highest;
    w.seen = shift >= kReplayWindow ? 0 : w.seen << shift;
    w.seen |= 1u;
    w.highest = h.sequence;
  } else {
    w.seen |= std::uint64_t{1} << (w.highest - h.sequence);
  }
}

}  // namespace drhc::wire
