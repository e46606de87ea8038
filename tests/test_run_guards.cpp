// Numerical guards and failing runs (docs/RELIABILITY.md):
//  * Simulation::check_numerics stops a blow-up with a bdem::Error naming
//    the step, the particle and the likely cause: a particle whose mass was
//    made far too small for the time step, a NaN position, kinetic energy
//    from nothing; it never trips in a normal cyclic run with damage;
//  * a failing run of the monotonic_compression driver (bad parameter
//    file, missing or corrupt packing, guard trip, kill -9, a resume from a
//    truncated checkpoint) leaves the outputs of the previous run in the
//    same --out folder byte-identical.
#include "check.hpp"
#include "engine_fixtures.hpp"
#include "subprocess.hpp"

#include <bdem/io/packing_text.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/rig/compression_test.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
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
using Sim = Simulation<fixtures::ElasticModel>;

namespace {

Sim lattice() {
  ParticleStore<double> p;
  const double r = 1e-3;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 4; ++c) p.add({2 * r * a, 2 * r * b, 2 * r * c}, r, 2400, 0);
  Sim sim(p, fixtures::one_phase_table(10e9, 0.5));
  sim.create_bonds({0.05, 1.0});
  return sim;
}


// Every file under `dir` (but the work folder of a run) and its bytes.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (e.is_regular_file() && rel.rfind("in_progress", 0) != 0) files[rel] = read_bytes(e.path());
  }
  return files;
}


}  // namespace

int main() {
  std::puts("a particle far too light for the time step (mass scaling too small)");
  {
    Sim sim = lattice();
    // A forced step is kept (an estimated one would follow the new mass).
    sim.set_time_step(0.3 * sim.critical_time_step());
    sim.particles().velocity[21] = {1e-3, 0, 0};
    sim.particles().mass[21] *= 1e-8;
    sim.particles().inertia[21] *= 1e-8;
    CHECK_THROWS_WITH(
        for (int k = 0; k < 200; ++k) {
          sim.step();
          sim.check_numerics(0.5, false);
        },
        "numerical blow-up at step ", "particle 21", "more than 0.5 x its radius",
        "exceeds this particle's critical estimate", "time step too large", "mass scaling");
    CHECK(sim.step_count() < 20);
  }
  std::puts("a position that is not finite (full scan)");
  {
    Sim sim = lattice();
    sim.run(5);
    sim.check_numerics(0.5, true);
    sim.particles().position[3].y() = std::numeric_limits<double>::quiet_NaN();
    sim.check_numerics(0.5, false);  // the cheap check does not scan positions
    CHECK_THROWS_WITH(sim.check_numerics(0.5, true), "numerical blow-up at step 5", "particle 3 ",
                      "not finite");
  }
  std::puts("kinetic energy without external work");
  {
    Sim sim = lattice();
    sim.particles().velocity[42] = {0, 0, 0.01};
    sim.run(2);
    sim.check_numerics(0.5, false);
    CHECK_THROWS_WITH(sim.check_numerics(0.5, true), "numerical blow-up at step 2", "particle 42 ",
                      "exceeds the external work done 0 J");
    sim.check_numerics(0, false);  // off
  }
  std::puts("no trip in a normal cyclic run with damage (checks every step, full every 20)");
  const auto packing = fixtures::small_concrete_packing(0.016, 0.032, 3e-3, 4.5e-3, 0.5);
  {
    ConcreteParameters m;
    m.bonding.gamma = 0.5;
    CompressionTestSettings ts;
    ts.strain_rate = 5;
    ts.output_every = 20;
    auto test = make_concrete_test(packing, m, Protocol::cyclic(2e-3, {0.5, 1.5}, 0.5e6), ts);
    std::size_t checks = 0;
    bool tripped = false;
    try {
      run_protocol(test, 20, {}, [&] {
        test.sim->check_numerics(0.5, test.sim->step_count() % 20 == 0);
        ++checks;
      });
    } catch (const Error& e) {
      std::printf("  unexpected: %s\n", e.what());
      tripped = true;
    }
    std::printf("  %zu steps checked, %zu bonds broken, no trip: %s\n", checks,
                test.sim->bonds().broken.size(), tripped ? "NO" : "yes");
    CHECK(!tripped && checks > 1000);
  }

#if defined(BDEM_MONOTONIC_DRIVER)
  std::puts("driver: failing runs leave the previous outputs in --out intact");
  const fs::path dir = fs::temp_directory_path() / ("bdem_test_guards_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_packing_text((dir / "small.txt").string(), packing);
  auto config = [&](const std::string& name, const std::string& packing_file, const std::string& run_extra) {
    std::ofstream(dir / name) << R"({
  "packing": {"file": ")" << packing_file << R"("},
  "model": {"gamma": 0.5},
  "protocol": {"type": "monotonic", "eps_c": 0.002, "final_strain": 0.0012},
  "run": {"strain_rate": 5, "output_every": 20, "vtk": true, "checkpoint_every": 200)"
                              << run_extra << "}\n}\n";
    return (dir / name).string();
  };
  const std::string exe = BDEM_MONOTONIC_DRIVER, out = (dir / "out").string();
  auto run = [&](std::vector<std::string> args, const std::string& log) {
    args.insert(args.begin(), exe);
    args.insert(args.end(), {"--threads", "1"});
    return wait_exit(spawn(args, dir / log));
  };
  CHECK(run({"--config", config("good.json", "small.txt", ""), "--out", out}, "good.log") == 0);
  const auto before = snapshot(out);
  std::printf("  previous run: %zu files\n", before.size());
  CHECK(before.count("curve.csv") && before.count("summary.json") && before.count("series.pvd"));
  CHECK(!fs::exists(dir / "out" / "in_progress"));
  auto intact = [&](const char* what, int rc, const std::string& log, const std::string& message) {
    const std::string text = read_bytes(dir / log);
    const bool same = snapshot(out) == before;
    std::printf("  %s: exit %d, previous outputs byte-identical: %s\n", what, rc, same ? "yes" : "NO");
    CHECK(same);
    if (!message.empty()) {
      CHECK(check::contains(text, message));
      const auto at = text.find("error:");
      if (at != std::string::npos) {
        const std::string line = text.substr(at, text.find('\n', at) - at);
        std::printf("    %s%s\n", line.substr(0, 400).c_str(), line.size() > 400 ? " ..." : "");
      }
    }
  };
  {
    std::ofstream(dir / "typo.json") << R"({"run": {"strain_rat": 5}, "packing": {"file": "small.txt"}})";
    const int rc = run({"--config", (dir / "typo.json").string(), "--out", out}, "typo.log");
    CHECK(rc == 2);
    intact("unknown key in the parameter file", rc, "typo.log", "strain_rat");
  }
  {
    const int rc = run({"--config", config("missing.json", "no_such_packing.txt", ""), "--out", out}, "missing.log");
    CHECK(rc == 2);
    intact("missing packing file", rc, "missing.log", "no_such_packing.txt");
  }
  {
    std::ofstream(dir / "garbage.txt") << "# bdem-packing-text 1\n1 2 3 oops\n";
    const int rc = run({"--config", config("garbage.json", "garbage.txt", ""), "--out", out}, "garbage.log");
    CHECK(rc == 2);
    intact("corrupt packing file", rc, "garbage.log", "garbage.txt");
  }
  {
    const int rc = run({"--config", config("trip.json", "small.txt", R"(, "guard_max_move": 1e-12)"), "--out", out},
                       "trip.log");
    CHECK(rc == 2);
    intact("guard trip", rc, "trip.log", "numerical blow-up at step ");
    const std::string text = read_bytes(dir / "trip.log");
    CHECK(check::contains(text, "particle ") && check::contains(text, "likely cause"));
    CHECK(fs::exists(dir / "out" / "in_progress" / "checkpoint_at_failure.bin"));
    CHECK(fs::exists(dir / "out" / "in_progress" / "vtk" / "1_failure_particles.vtu"));
  }
  {
    const pid_t pid = spawn({exe, "--config", (dir / "good.json").string(), "--out", out, "--threads", "1"},
                            dir / "kill.log");
    const fs::path partial = dir / "out" / "in_progress" / "curve.csv";
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while ((!fs::exists(partial) || fs::file_size(partial) < 20000) && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    kill(pid, SIGKILL);
    const int rc = wait_exit(pid);
    CHECK(rc == 128 + SIGKILL);
    intact("run killed with SIGKILL", rc, "kill.log", "");
    // Its restart files are there; a truncated checkpoint is refused by
    // --resume, and the killed run's partial outputs are not touched.
    const fs::path ck = dir / "out" / "in_progress" / "checkpoint.bin";
    CHECK(fs::exists(ck));
    if (fs::exists(ck)) {
      fs::resize_file(ck, fs::file_size(ck) / 2);
      const std::string partial_before = read_bytes(partial);
      const int resumed = run({"--resume", out}, "resume.log");
      CHECK(resumed == 2);
      intact("--resume from a truncated checkpoint", resumed, "resume.log", "truncated");
      CHECK(read_bytes(partial) == partial_before);
    }
  }
  fs::remove_all(dir);
#else
  std::puts("driver part skipped (BDEM_MONOTONIC_DRIVER not set: examples not built)");
#endif
  return check::report("test_run_guards");
}
