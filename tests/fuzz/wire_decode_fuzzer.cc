// libFuzzer target: Decode must never crash, hang or read out of bounds on any
// bytes, with signing off and on. Build with -DDRHC_FUZZ=ON and clang, then
//   build-fuzz/bin/wire_decode_fuzzer tests/fuzz/corpus
#include <cstddef>
#include <cstdint>

#include "common/wire/codec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace drhc::wire;
  // Fresh decoders per input: a static one would remember the corpus's
  // sequence numbers and reject most mutations as replays before the payload
  // parser runs, and a crash would depend on the inputs before it.
  Decoder plain;
  Decoder keyed(DecoderConfig{Key{}, {}});
  const std::span<const std::uint8_t> d(data, size);
  plain.Decode(d);
  keyed.Decode(d);
  return 0;
}
