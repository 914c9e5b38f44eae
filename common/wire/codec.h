// The wire codec: pure Encode/Decode between messages and datagrams (bytes in,
// bytes out, no sockets).
//
// Datagram layout, little-endian:
//   header (36 B): magic u16 | version u8 | type u8 | flags u16 | sender u16 |
//                  epoch u64 | sequence u64 | send_time_us i64 |
//                  payload_size u16 | reserved u16 (0)
//   payload (payload_size B)
//   CRC-32C (4 B) over header and payload
//   tag (16 B, when flags has kFlagSigned): HMAC-SHA256 over everything
//   before it, truncated to 128 bits
//
// The epoch is the sender's boot time (µs); with the sequence number it feeds
// a per-sender sliding window that accepts reordering within the window and
// rejects duplicates, anything older, and any packet of an earlier epoch. A
// restarted sender (a later epoch) is accepted at once; replays of its
// packets from before the restart are not.
//
// Decode checks everything before trusting anything; each rejection has its
// own counter and a rejected datagram changes no state.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

// OpenSSL's EVP_MAC_CTX (openssl/types.h), held by Signer.
struct evp_mac_ctx_st;

#include "common/wire/messages.h"

namespace drhc::wire {

inline constexpr std::uint16_t kMagic = 0xD7C3;
// clock_master's sender id (the testbed processes' are in link/envelope.h).
inline constexpr std::uint16_t kClockMasterSender = 0xFFFF;
// 2: StatePlan carries its planned inputs; 3: Truth names the Command played;
// 4: so does Actuation.
inline constexpr std::uint8_t kVersion = 4;
inline constexpr std::size_t kHeaderSize = 36;
inline constexpr std::size_t kCrcSize = 4;
inline constexpr std::size_t kTagSize = 16;
inline constexpr std::uint16_t kFlagSigned = 0x0001;
// Larger than any valid datagram (a full StatePlan is under 700 B); receive
// buffers are this size plus one byte so truncation is detectable.
inline constexpr std::size_t kMaxDatagramSize = 1200;
inline constexpr int kReplayWindow = 64;  // sequence numbers
// Every number on the wire must be finite and within ±kMaxMagnitude.
inline constexpr double kMaxMagnitude = 1e6;
// A header's send time (global µs) must lie within ±100 years.
inline constexpr std::int64_t kMaxSendTimeUs = 100LL * 365 * 24 * 3600 * 1'000'000;
// A payload's own global times (a Truth's, a capture, a plan's start, a
// Command's start, an Actuation's) lie within this of the datagram's send
// stamp; a TimeSyncReply's turnaround t3 − t2 is in [0, this]. Anything else
// is rejected as a bad field: one Truth that jumps 1e12 µs must not make the
// camera queue a frame for every 40 ms of the jump.
inline constexpr std::int64_t kMaxStampSkewUs = 60'000'000;
// Whether payload's times are plausible for a datagram stamped send_time_us.
bool TimesPlausible(const Payload& payload, std::int64_t send_time_us);
// The bytes of payload's unsigned datagram (header, payload, CRC): what a
// run's traffic is counted in where nothing is encoded (lockstep).
std::size_t DatagramSize(const Payload& payload);

using Key = std::array<std::uint8_t, 32>;
// The sender field of a datagram's header as it stands, unchecked (what a
// rejected datagram claims to be, for counting rejects); 0 when too short.
std::uint16_t ClaimedSender(std::span<const std::uint8_t> datagram);

// Reads a key file: 64 hexadecimal characters (32 bytes), whitespace ignored.
// Throws std::runtime_error naming the file and what is wrong.
Key LoadKeyFile(const std::string& path);

// HMAC-SHA256 under one key, truncated to kTagSize: the datagram's tag. The
// context is keyed once and reused, where OpenSSL's one-shot HMAC() looks up
// the digest and keys a fresh context for every datagram (1.28 µs against
// 0.38 µs for 320 bytes here: build/bin/wire_bench). Copies hold their own
// context; not for use from two threads at once.
class Signer {
 public:
  explicit Signer(const Key& key);
  Signer(const Signer& other);
  Signer& operator=(const Signer& other);
  Signer(Signer&&) noexcept = default;
  Signer& operator=(Signer&&) noexcept = default;
  ~Signer() = default;
  std::array<std::uint8_t, kTagSize> Tag(std::span<const std::uint8_t> data) const;

 private:
  struct Free {
    void operator()(evp_mac_ctx_st* ctx) const;
  };
  std::unique_ptr<evp_mac_ctx_st, Free> ctx_;
};

struct Header {
  MessageType type = MessageType::kHeartbeat;
  std::uint16_t flags = 0;
  std::uint16_t sender = 0;
  std::uint64_t epoch = 0;
  std::uint64_t sequence = 0;
  std::int64_t send_time_us = 0;
  std::uint16_t payload_size = 0;
};

struct Message {
  Header header;
  Payload payload;
};

class Encoder {
 public:
  Encoder(std::uint16_t sender, std::uint64_t epoch, std::optional<Key> key = std::nullopt);
  // One datagram; sequence numbers count up from 1. Throws std::invalid_argument
  // for a payload that Decode would reject (sizes, non-finite numbers).
  std::vector<std::uint8_t> Encode(const Payload& payload, std::int64_t send_time_us);
  std::uint64_t next_sequence() const { return sequence_ + 1; }

 private:
  std::uint16_t sender_;
  std::uint64_t epoch_;
  std::optional<Signer> signer_;
  std::uint64_t sequence_ = 0;
};

enum class Reject : std::uint8_t {
  kTruncated,  // the kernel cut the datagram (MSG_TRUNC)
  kShort,      // shorter than header + CRC
  kOversize,   // longer than kMaxDatagramSize
  kBadMagic,
  kBadVersion,
  kBadFlags,  // unknown flag bits
  kUnknownType,
  kLengthMismatch,  // header's payload size disagrees with the datagram
  kBadCrc,
  kMissingTag,  // signing is on and the datagram is not signed
  kBadTag,
  kUnexpectedTag,  // signed, but this receiver has no key to check it
  kUnknownSender,
  kReplay,    // duplicate, older than the window, or an earlier epoch
  kBadField,  // payload malformed, non-finite or out of range
};
inline constexpr int kRejectReasons = static_cast<int>(Reject::kBadField) + 1;
std::string_view ToString(Reject r);

struct DecodeStats {
  std::uint64_t accepted = 0;
  std::array<std::uint64_t, kRejectReasons> rejected{};
  std::uint64_t operator[](Reject r) const { return rejected[static_cast<int>(r)]; }
  std::uint64_t total_rejected() const;
};

struct DecoderConfig {
  std::optional<Key> key;                    // signing on when set
  std::vector<std::uint16_t> known_senders;  // empty: any sender
};

class Decoder {
 public:
  explicit Decoder(DecoderConfig config = {});
  // truncated: the receive call reported MSG_TRUNC. source: where the
  // datagram came from (IPv4 address << 16 | port; 0 if unknown). The replay
  // window is kept per sender id and source, so datagrams claiming a sender's
  // id from another address (unsigned, a forger can claim any id) cannot
  // advance that sender's epoch or sequence and lock it out. nullopt when
  // rejected; last_reject() then says why.
  std::optional<Message> Decode(std::span<const std::uint8_t> datagram, bool truncated = false,
                                std::uint64_t source = 0);
  const DecodeStats& stats() const { return stats_; }
  Reject last_reject() const { return last_reject_; }

 private:
  struct Window {
    std::uint64_t epoch = 0;
    std::uint64_t highest = 0;
    std::uint64_t seen = 0;  // bit i: highest − i was accepted
  };
  std::optional<Message> Fail(Reject r);
  bool IsReplay(const Header& h, std::uint64_t key) const;
  void Commit(const Header& h, std::uint64_t key);

  DecoderConfig config_;
  std::optional<Signer> signer_;  // config_.key's
  DecodeStats stats_;
  Reject last_reject_ = Reject::kShort;
  std::unordered_map<std::uint64_t, Window> windows_;  // by source << 16 | sender
};

// CRC-32C (Castagnoli), as used by iSCSI and ext4.
std::uint32_t Crc32c(std::span<const std::uint8_t> data);

}  // namespace drhc::wire
