// libFuzzer target: Decode must never crash, hang or read out of bounds on any
// bytes, with signing off and on, and neither must what consumes an accepted
// message: the plant, camera, radio and node cores and the viewer's view of
// the fleet (and its frame). The same bytes, as text, are also a message
// from a web page to the viewer, which must refuse it or act on it. Most
// mutations would die at the CRC, so the CRC is recomputed over the mutated
// header and payload first (when the datagram's own size field says where it
// goes): the mutations then reach the payload parser, the field checks and
// the cores.
// Build with clang and -DDRHC_FUZZ=ON (scripts/sanitize does), then
//   build-fuzz/bin/wire_decode_fuzzer tests/fuzz/corpus
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "common/config/scenario.h"
#include "common/node/node_core.h"
#include "common/testbed/plant_core.h"
#include "common/testbed/radio_core.h"
#include "common/testbed/vision_core.h"
#include "common/view/viewer_app.h"
#include "common/wire/codec.h"

namespace {

using namespace drhc;

// The cores of a mixed-reality fleet (camera and radio for vehicle 1, two
// simulated followers). A consumer's state lives as long as its process
// does, so it is kept across inputs, for 10 000 of them at a time: a run's
// summaries (every plan's delay, every step) grow with it, and libFuzzer
// would otherwise stop at its memory limit.
struct Consumers {
  Scenario sc = LoadScenario(DRHC_SCENARIO_DIR "/wheeled_formation_3_mixed_a.yaml");
  PlantCore plant{sc.testbed, nullptr};
  VisionCore vision{sc.testbed, nullptr};
  RadioCore radio{sc.testbed, nullptr, nullptr};
  NodeCore<WheeledModel> leader{NodeConfigOf(sc, 1), nullptr};
  NodeCore<WheeledModel> follower{NodeConfigOf(sc, 2), nullptr};
  view::Scene scene = view::SceneOf(sc, "fuzz");
  view::ViewerApp viewer{scene, {}, [this] { return std::optional<std::int64_t>(now_us); }};
  std::int64_t now_us = 0;

  Consumers() { viewer.OnClientOpen(1); }  // a page is open: its reports are kept

  void Consume(const wire::Message& m) {
    now_us += 1'000;
    const Arrival a{m.payload, m.header.send_time_us, now_us, 0, PartyOfSender(m.header.sender)};
    plant.OnMessage(a);
    vision.OnMessage(a);
    radio.OnMessage(a);
    leader.OnMessage(a);
    follower.OnMessage(a);
    viewer.OnPayload(m.payload);
    if (now_us % 64'000 == 0) viewer.FrameText();  // every 64th message: the page's frame
    Outbox out;
    plant.Step(now_us, &out);
    vision.Tick(now_us, &out);
    radio.Tick(CoreTime::Exact(now_us), &out);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace drhc::wire;
  static std::unique_ptr<Consumers> consumers;
  static int inputs = 0;
  if (!consumers || ++inputs % 10'000 == 0) consumers = std::make_unique<Consumers>();
  // Fresh decoders per input: a static one would remember the corpus's
  // sequence numbers and reject most mutations as replays before the payload
  // parser runs, and a crash would depend on the inputs before it.
  Decoder plain;
  Decoder keyed(DecoderConfig{Key{}, {}});
  std::vector<std::uint8_t> d(data, data + size);
  if (d.size() >= kHeaderSize + kCrcSize) {
    std::uint16_t payload_size;
    std::memcpy(&payload_size, d.data() + 32, sizeof payload_size);  // little-endian hosts
    const std::size_t body_end = kHeaderSize + payload_size;
    if (body_end + kCrcSize <= d.size()) {
      const std::uint32_t crc = Crc32c(std::span(d.data(), body_end));
      std::memcpy(d.data() + body_end, &crc, sizeof crc);
    }
  }
  const std::span<const std::uint8_t> bytes(d.data(), d.size());
  if (const auto m = plain.Decode(bytes)) consumers->Consume(*m);
  if (const auto m = keyed.Decode(bytes)) consumers->Consume(*m);
  consumers->viewer.OnClientMessage(
      1, std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
