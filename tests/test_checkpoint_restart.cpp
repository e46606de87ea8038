// Checkpoint and restart (docs/RELIABILITY.md) on a small concrete sample
// (~250 particles) through a short cyclic protocol:
//  * in-process: a run stopped at random steps, saved, loaded into a new
//    Simulation + rig and continued gives curve rows bit-identical to the
//    uninterrupted run;
//  * a truncated, corrupted, foreign or wrong-version checkpoint is refused
//    with a bdem::Error naming the file and what is wrong;
//  * the cyclic_compression driver (path from CMake): a run killed with
//    SIGKILL at a random instant and continued with --resume writes
//    curve.csv, cycles.csv and crack_events.csv byte-identical to an
//    uninterrupted run (1 thread; the engine is bit-identical for any
//    thread count, the resumed half runs on 2 to show it).
#include "check.hpp"
#include "engine_fixtures.hpp"
#include "subprocess.hpp"

#include <bdem/io/checkpoint.hpp>
#include <bdem/io/packing_text.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/rig/compression_test.hpp>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <csignal>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace bdem;
namespace fs = std::filesystem;
using subprocess::read_bytes;
using subprocess::spawn;
using subprocess::wait_exit;

namespace {

Packing<double> small_packing() {
  return fixtures::small_concrete_packing(0.016, 0.032, 3e-3, 4.5e-3, 0.5);
}

void write_bytes(const fs::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << s;
}

bool same_rows(const std::vector<CurveRow>& a, const std::vector<CurveRow>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto x = curve_values(a[k]), y = curve_values(b[k]);
    if (x.size() != y.size() || std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) != 0) {
      std::printf("  row %zu differs (step %llu)\n", k, (unsigned long long)a[k].step);
      return false;
    }
  }
  return true;
}

std::size_t line_count(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

}  // namespace

int main() {
  const auto t_start = std::chrono::steady_clock::now();
  std::random_device device;
  const unsigned seed = device();
  std::mt19937 random(seed);
  std::printf("random seed %u\n", seed);
  const fs::path dir = fs::temp_directory_path() / ("bdem_test_checkpoint_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);

  const auto packing = small_packing();
  const auto model = fixtures::removing_concrete();
  const Protocol protocol = Protocol::cyclic(2e-3, {0.5, 1.0, 1.5}, 0.5e6);
  CompressionTestSettings ts;
  ts.strain_rate = 5;
  ts.output_every = 20;

  std::puts("in-process: stop at random steps, save, load into a new run, continue");
  auto reference = make_concrete_test(packing, model, protocol, ts);
  const auto rows = run_protocol(reference, ts.output_every);
  const std::uint64_t steps = reference.sim->step_count();
  std::printf("  sample: %zu particles, %zu bonds; %llu steps, %zu rows, %zu bonds broken\n",
              packing.size(), reference.bonds0, (unsigned long long)steps, rows.size(),
              reference.sim->bonds().broken.size());
  CHECK(packing.size() >= 200 && packing.size() <= 400);
  CHECK(reference.sim->bonds().broken.size() > 0);  // the law state and the crack record matter
  const fs::path file = dir / "state.bin";
  for (int trial = 0; trial < 2; ++trial) {
    const std::uint64_t stop = std::uniform_int_distribution<std::uint64_t>(1, steps - 1)(random);
    {
      auto t = make_concrete_test(packing, model, protocol, ts);
      ProtocolRun run;
      protocol_start(t, run);
      protocol_steps(t, run, ts.output_every, {}, [&] { return t.sim->step_count() < stop; });
      CheckpointWriter w;
      t.sim->checkpoint(w);
      t.rig->checkpoint(w);
      w(run);
      write_checkpoint_file(file, w);
    }
    CHECK(!fs::exists(dir / "state.bin.tmp"));
    auto t = make_concrete_test(packing, model, protocol, ts);
    auto r = CheckpointReader::open(file);
    ProtocolRun run;
    t.sim->checkpoint(r);
    t.rig->checkpoint(r);
    r(run);
    r.finish();
    CHECK(t.sim->step_count() == stop);
    protocol_steps(t, run, ts.output_every, {}, {});
    protocol_record(t, run, {});
    const bool same = same_rows(rows, run.rows);
    std::printf("  stopped at step %llu of %llu: continued rows bit-identical: %s\n",
                (unsigned long long)stop, (unsigned long long)steps, same ? "yes" : "NO");
    CHECK(same);
    CHECK(t.sim->bonds().broken.size() == reference.sim->bonds().broken.size());
  }

  std::puts("flags and empty vectors (found by fuzz_checkpoint): round trip, a flag byte of 45 refused");
  {
    CheckpointWriter w;
    bool flag = true;
    std::vector<double> empty;
    std::vector<std::uint8_t> none;
    w.section("unit");
    w(flag);
    w(empty);
    w(none);
    {
      CheckpointReader r(w.file(), "unit.bin");
      bool f2 = false;
      std::vector<double> e2{1.0};
      std::vector<std::uint8_t> n2{7};
      r.section("unit");
      r(f2);
      r(e2);
      r(n2);
      r.finish();
      CHECK(f2 && e2.empty() && n2.empty());
    }
    // The flag is the byte after the section tag (8-byte length + "unit").
    std::string payload = w.payload();
    payload[8 + 4] = char(45);
    CheckpointWriter bad;
    bad.bytes(payload.data(), payload.size());
    CheckpointReader r(bad.file(), "unit.bin");
    bool f3 = false;
    r.section("unit");
    CHECK_THROWS_WITH(r(f3), "unit.bin", "corrupt: a flag in section 'unit' is 45, not 0 or 1");
  }
  std::puts("damaged and foreign checkpoints are refused");
  {
    const std::string good = read_bytes(file);
    auto load = [&](const std::string& bytes) {
      write_bytes(dir / "bad.bin", bytes);
      auto t = make_concrete_test(packing, model, protocol, ts);
      auto r = CheckpointReader::open(dir / "bad.bin");
      ProtocolRun run;
      t.sim->checkpoint(r);
      t.rig->checkpoint(r);
      r(run);
      r.finish();
    };
    const std::size_t cut = std::uniform_int_distribution<std::size_t>(33, good.size() - 1)(random);
    CHECK_THROWS_WITH(load(good.substr(0, cut)), "bad.bin", "truncated");
    CHECK_THROWS_WITH(load(good.substr(0, 20)), "bad.bin", "truncated", "header");
    CHECK_THROWS_WITH(load(""), "bad.bin", "not a bdem checkpoint");
    std::string flipped = good;
    flipped[std::uniform_int_distribution<std::size_t>(32, good.size() - 1)(random)] ^= 0x5a;
    CHECK_THROWS_WITH(load(flipped), "bad.bin", "corrupt", "checksum");
    std::string version = good;
    const std::uint32_t newer = checkpoint_format_version + 1;
    std::memcpy(&version[8], &newer, 4);
    const std::string found = "format version " + std::to_string(newer),
                      reads = "reads version " + std::to_string(checkpoint_format_version);
    CHECK_THROWS_WITH(load(version), "bad.bin", found.c_str(), reads.c_str());
    CHECK_THROWS_WITH(load(good + "x"), "bad.bin", "corrupt");
    CHECK_THROWS_WITH(CheckpointReader::open(dir / "missing.bin"), "missing.bin", "cannot open");
    // Another model type, and another sample, are not this run's state.
    ParticleStore<double> p;
    for (int k = 0; k < 4; ++k) p.add({0.002 * k, 0, 0}, 1e-3, 2400, 0);
    Simulation<fixtures::ElasticModel> other(p, fixtures::one_phase_table());
    other.create_bonds({0.05, 1.0});
    other.run(3);
    CheckpointWriter w;
    other.checkpoint(w);
    write_checkpoint_file(dir / "bad.bin", w);
    CHECK_THROWS_WITH(
        {
          auto t = make_concrete_test(packing, model, protocol, ts);
          auto r = CheckpointReader::open(dir / "bad.bin");
          t.sim->checkpoint(r);
        },
        "bad.bin", "model type", "ElasticModel", "ConcreteModel");
    p.add({0.01, 0, 0}, 1e-3, 2400, 0);
    Simulation<fixtures::ElasticModel> more(p, fixtures::one_phase_table());
    CHECK_THROWS_WITH(
        {
          auto r = CheckpointReader::open(dir / "bad.bin");
          more.checkpoint(r);
        },
        "bad.bin", "particle count is 4 in the checkpoint but 5");
    // A different protocol is refused by the rig.
    CHECK_THROWS_WITH(
        {
          auto t = make_concrete_test(packing, model, Protocol::cyclic(2e-3, {0.5, 1.2}, 0.5e6), ts);
          auto r = CheckpointReader::open(file);
          t.sim->checkpoint(r);
          t.rig->checkpoint(r);
        },
        "state.bin", "rig protocol");
  }

#if defined(BDEM_CYCLIC_DRIVER)
  std::puts("driver: kill -9 at a random instant, --resume, compare the files");
  {
    write_packing_text((dir / "small.txt").string(), packing);
    {
      std::ofstream c(dir / "small.json");
      c << R"({
  "packing": {"file": "small.txt"},
  "model": {"gamma": 0.5,
    "mortar": {"softening": "exponential", "tension_softening": 0.002, "shear_softening": 0.002,
               "compression_softening": 0.001, "sigma_c": 60e6},
    "itz": {"softening": "exponential", "tension_softening": 0.002, "shear_softening": 0.002,
            "compression_softening": 0.001, "sigma_c": 60e6}},
  "protocol": {"type": "cyclic", "eps_c": 0.002, "multiples": [0.5, 1.0, 1.5], "sigma_min": 0.5e6},
  "run": {"strain_rate": 5, "output_every": 20, "vtk": false, "checkpoint_every": 250}
})";
    }
    const std::string exe = BDEM_CYCLIC_DRIVER, config = (dir / "small.json").string();
    const fs::path a = dir / "a", b = dir / "b";
    CHECK(wait_exit(spawn({exe, "--config", config, "--out", a.string(), "--threads", "1"}, dir / "a.log")) == 0);
    const std::size_t total_lines = line_count(a / "curve.csv");
    // Kill once the run has written a random number of rows.
    const std::size_t wanted = std::uniform_int_distribution<std::size_t>(20, total_lines * 4 / 5)(random);
    const pid_t pid = spawn({exe, "--config", config, "--out", b.string(), "--threads", "1"}, dir / "b1.log");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (line_count(b / "in_progress" / "curve.csv") < wanted && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    kill(pid, SIGKILL);
    const int killed = wait_exit(pid);
    const std::size_t at_kill = line_count(b / "in_progress" / "curve.csv");
    std::printf("  killed (status %d) with %zu of %zu curve lines written\n", killed, at_kill, total_lines);
    CHECK(killed == 128 + SIGKILL);
    CHECK(!fs::exists(b / "curve.csv"));  // nothing published by the killed run
    CHECK(wait_exit(spawn({exe, "--resume", b.string(), "--threads", "2"}, dir / "b2.log")) == 0);
    const std::string log = read_bytes(dir / "b2.log");
    std::printf("  %s\n", log.substr(log.find("resume"), log.find('\n', log.find("resume")) - log.find("resume")).c_str());
    for (const char* name : {"curve.csv", "cycles.csv", "crack_events.csv"}) {
      const std::string x = read_bytes(a / name), y = read_bytes(b / name);
      std::printf("  %s: %zu bytes, resumed run byte-identical: %s\n", name, x.size(), x == y ? "yes" : "NO");
      CHECK(!x.empty() && x == y);
    }
    CHECK(line_count(a / "cycles.csv") == 3);  // header + 2 cycles
    CHECK(!fs::exists(b / "in_progress"));     // a finished run leaves no restart files
  }
#else
  std::puts("driver part skipped (BDEM_CYCLIC_DRIVER not set: examples not built)");
#endif
  fs::remove_all(dir);
  std::printf("%.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  return check::report("test_checkpoint_restart");
}
