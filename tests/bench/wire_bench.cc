// The wire's cost per datagram: encoding and decoding a StatePlan of 51
// positions (a 1 s plan at 50 Hz), unsigned and signed, and the tag alone
// against OpenSSL's one-shot HMAC(), which keys a fresh context every call
// (what wire::Signer replaced). Run: build/bin/wire_bench
#include <benchmark/benchmark.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <array>
#include <cstdint>
#include <vector>

#include "common/wire/codec.h"

namespace {

using namespace drhc::wire;

Key TestKey() {
  Key k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(7 * i + 1);
  return k;
}

StatePlan Plan51() {
  StatePlan p;
  p.vehicle = 3;
  p.state_time_us = 1'000'000;
  p.state = {2.3, 0.9, 0.1, 1.0, 1.0};
  p.plan_start_us = 1'000'000;
  p.plan_dt_us = 20'000;
  for (int k = 0; k < 51; ++k) p.positions.push_back({2.3f + 0.01f * k, 0.9f});
  return p;
}

void EncodeDecode(benchmark::State& state, bool signed_) {
  const std::optional<Key> key = signed_ ? std::optional<Key>(TestKey()) : std::nullopt;
  Encoder enc(3, 1, key);
  Decoder dec(DecoderConfig{key, {}});
  const Payload plan = Plan51();
  std::int64_t t = 1'000'000;
  for (auto _ : state) {
    const auto bytes = enc.Encode(plan, t += 1000);
    benchmark::DoNotOptimize(dec.Decode(bytes));
  }
}
BENCHMARK_CAPTURE(EncodeDecode, unsigned, false);
BENCHMARK_CAPTURE(EncodeDecode, signed, true);

void TagSigner(benchmark::State& state) {
  const Signer signer(TestKey());
  std::vector<std::uint8_t> data(320, 3);
  for (auto _ : state) {
    ++data[0];
    benchmark::DoNotOptimize(signer.Tag(data));
  }
}
BENCHMARK(TagSigner);

void TagOneShotHmac(benchmark::State& state) {
  const Key key = TestKey();
  std::vector<std::uint8_t> data(320, 3);
  std::array<unsigned char, EVP_MAX_MD_SIZE> mac{};
  unsigned int len = 0;
  for (auto _ : state) {
    ++data[0];
    benchmark::DoNotOptimize(HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()),
                                  data.data(), data.size(), mac.data(), &len));
  }
}
BENCHMARK(TagOneShotHmac);

}  // namespace

BENCHMARK_MAIN();
