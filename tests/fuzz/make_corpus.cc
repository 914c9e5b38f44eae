// Writes the seed corpus of the Decode fuzzer: one valid datagram of every
// message type, unsigned and signed with the all-zero key, into DIR.
//   build/bin/wire_corpus tests/fuzz/corpus
#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/wire/codec.h"

int main(int argc, char** argv) {
  using namespace drhc::wire;
  if (argc != 2) {
    std::cerr << "usage: wire_corpus DIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  StatePlan plan{3,    1000, {1, 2, 0.5}, 1000, 20000, {{0.1f, 0.2f}, {0.3f, 0.4f}},
                 1.5f, 2,    1,           2,    {0.5f, -0.5f, 0.25f, -0.25f}};
  Command cmd{3, 1000, 20000, 2, {1.0f, -1.0f, 2.0f, -2.0f}};
  const Payload all[] = {TimeBeacon{5},
                         TimeSyncRequest{6},
                         TimeSyncReply{1, 2, 3},
                         Truth{1, 5, {1, 2, 3, 4, 5}, {0.5, 0.6}, Played::kCommand, 5},
                         Measurement{1, 5, {1, 2, 3}, {0.1, 0.2, 0.3}},
                         plan,
                         cmd,
                         Actuation{1, 5, {1.5, -1.5}, Played::kCommand, 4},
                         Heartbeat{1, 0},
                         Ping{1, 5},
                         Pong{1, 5, 6},
                         NodeStatus{1, 5, 1.5f, 2, 0, 0, 0, 0, 40.0f, 0.2f, 30.0f, {{2, 1, 10.0f}}}};
  for (bool sign : {false, true}) {
    Encoder enc(1, 1000, sign ? std::optional<Key>(Key{}) : std::nullopt);
    for (const Payload& p : all) {
      const auto bytes = enc.Encode(p, 100);
      const auto name = dir / ("type" + std::to_string(static_cast<int>(TypeOf(p))) +
                               (sign ? "_signed" : "") + ".bin");
      std::ofstream(name, std::ios::binary)
          .write(reinterpret_cast<const char*>(bytes.data()),
                 static_cast<std::streamsize>(bytes.size()));
    }
  }
  std::cout << "wrote " << 2 * std::size(all) << " datagrams to " << dir << "\n";
  return 0;
}
