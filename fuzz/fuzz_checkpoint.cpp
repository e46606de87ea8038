// libFuzzer target: the checkpoint reader (io/checkpoint.hpp) with the
// state loaders of the Simulation, the compression rig and the protocol
// run, as `--resume` calls them. The input is a checkpoint *payload*: the
// target wraps it in a valid header (magic, version, byte order, size,
// checksum), so the fuzzer works on what a damaged or hostile file could
// still carry past the checksum (section tags, lengths, counts, indices).
// Any payload either loads or is refused with bdem::Error; what loads must
// survive one step (a state the loaders accept must be one the engine can
// run, or the guards stop it with bdem::Error). Anything else is a crash.
//
// The sample is a 5-particle bonded column (a checkpoint of it is a few
// kilobytes); `--write-seed FILE` writes the payload of a valid
// checkpoint of it after a few steps (the seed in fuzz/corpus/checkpoint/).
#include <bdem/io/checkpoint.hpp>
#include <bdem/rig/compression_test.hpp>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

namespace {

bdem::Packing<double> column() {
  bdem::Packing<double> p;
  p.domain = bdem::DomainSpec<double>::cylinder(4e-3, 10e-3);
  p.phase_names = {"aggregate", "mortar"};
  for (int k = 0; k < 5; ++k) {
    p.position.push_back({0.0, 0.0, 1e-3 + 2e-3 * k});
    p.radius.push_back(1e-3);
    p.phase.push_back(k == 2 ? 0 : 1);  // one aggregate between mortar particles
  }
  return p;
}

const bdem::Protocol& protocol() {
  static const bdem::Protocol p = bdem::Protocol::cyclic(2e-3, {0.5, 1.0}, 0.5e6);
  return p;
}

bdem::CompressionTestSettings settings() {
  bdem::CompressionTestSettings s;
  s.strain_rate = 5;
  s.output_every = 5;
  return s;
}

bdem::ConcreteCompressionTest make_test() {
  return bdem::make_concrete_test(column(), bdem::ConcreteParameters{}, protocol(), settings());
}

// The payload in a valid file: the writer's own header (magic, version,
// byte order, size, checksum).
std::string with_header(const std::string& payload) {
  bdem::CheckpointWriter w;
  w.bytes(payload.data(), payload.size());
  return w.file();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  // --write-seed FILE: the payload of a valid checkpoint, then exit.
  for (int k = 1; k + 1 < *argc; ++k) {
    if (std::strcmp((*argv)[k], "--write-seed") != 0) continue;
    auto t = make_test();
    bdem::ProtocolRun run;
    bdem::protocol_start(t, run);
    bdem::protocol_steps(t, run, settings().output_every, {}, [&] { return t.sim->step_count() < 12; });
    bdem::CheckpointWriter w;
    t.sim->checkpoint(w);
    t.rig->checkpoint(w);
    w(run);
    std::ofstream((*argv)[k + 1], std::ios::binary) << w.payload();
    std::printf("wrote a %zu-byte payload to %s\n", w.payload().size(), (*argv)[k + 1]);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string payload(reinterpret_cast<const char*>(data), size);
  auto t = make_test();
  try {
    bdem::CheckpointReader r(with_header(payload), "fuzz");
    bdem::ProtocolRun run;
    t.sim->checkpoint(r);
    t.rig->checkpoint(r);
    r(run);
    r.finish();
    t.sim->step();
  } catch (const bdem::Error&) {
    return 0;
  }
  return 0;
}
