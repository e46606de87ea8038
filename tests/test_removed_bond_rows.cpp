// Bonds whose law removes them at breakage (crack faces off): their rows
// die where they stand (BondStore::dead) and are compacted out later
// (docs/ENGINE.md, "Dead rows"):
//  * the store: kill, the count, compact_dead, the flags in row copies and
//    history copies, no save with dead rows;
//  * a small cylinder through a cyclic protocol past the peak, with the
//    removing law, on one thread (scatter), two (the two-pass gather, the
//    owned pass) and two with the automatic choice: curve rows and cycles
//    bit-identical between them and to a run that compacts after every
//    step, dead rows standing during the run, and the same results as the
//    engine that compacted the store at every break step: against tests/data/removed_bonds/reference.txt, written by this
//    program (--write-reference FILE) built on the commit before the dead
//    rows (0a51c82): curve rows before the first breakage within 1e-9
//    relative, every row and the cycles (cycles.csv) within 1e-6.
// Builds against that older engine too (its part on the store is skipped).
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <bdem/concrete.hpp>
#include <bdem/core/error.hpp>
#include <bdem/io/checkpoint.hpp>
#include <bdem/rig/compression_test.hpp>
#include <bdem/rig/cycles.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace bdem;

namespace {

#if defined(BDEM_SIMULATION_HAS_DEAD_BOND_ROWS)
void store_rows() {
  using Store = BondStore<double, CyclicDamageBond<double>::State>;
  Store B;
  for (Index k = 0; k < 6; ++k) B.add(k, k + 1, 0, 1.0 + k, 1.0, 0.5);
  CHECK(B.dead_rows() == 0 && B.dead.size() == 6 && B.columns_agree());
  const auto v0 = B.mask_version();
  B.kill(1);
  B.kill(4);
  B.kill(4);  // (twice: once)
  CHECK(B.dead_rows() == 2 && B.is_dead(1) && B.is_dead(4) && !B.is_dead(0));
  CHECK(B.mask_version() != v0 && B.size() == 6);
  // A copy of rows and a copy of history carry the flags.
  const Store part = B.rows({0, 1, 4});
  CHECK(part.dead_rows() == 2 && !part.is_dead(0) && part.is_dead(1) && part.is_dead(2));
  Store other = B.rows({0, 2});
  CHECK(other.dead_rows() == 0);
  const auto v1 = other.mask_version();
  other.copy_history(B, {4, 2});
  CHECK(other.dead_rows() == 1 && other.is_dead(0) && !other.is_dead(1) && other.mask_version() != v1);
  // A save refuses dead rows; compact_dead removes them in order.
  bool refused = false;
  try {
    CheckpointWriter w;
    w(B);
  } catch (const Error&) {
    refused = true;
  }
  CHECK(refused);
  CHECK(B.compact_dead() == 2);
  CHECK(B.size() == 4 && B.dead_rows() == 0 && B.columns_agree());
  CHECK(B.id[0] == 0 && B.id[1] == 2 && B.id[2] == 3 && B.id[3] == 5);
  CHECK(B.compact_dead() == 0);
}
#endif

struct Result {
  std::vector<CurveRow> rows;
  std::vector<CycleRecord> cycles;
  std::size_t most_dead = 0, broken = 0;
};

// compact_every_step: a read of the bonds after every step (bonds()
// compacts the dead rows: the store of the engine that compacted at every
// break step).
Result run(ForceScheme scheme, int threads, bool compact_every_step = false) {
  const auto packing = fixtures::small_concrete_packing(0.016, 0.032, 3e-3, 4.5e-3, 0.5);
  const auto model = fixtures::removing_concrete();
  SimulationSettings<double> ss;
  ss.local_damping = 0.3;
  ss.adaptive_time_step = true;  // (the stiffness of the bonds left after breaks)
  ss.force_scheme = scheme;
  ConcreteCompressionTest t;
  t.sim = std::make_unique<ConcreteSimulation>(concrete_particles(packing, model),
                                               make_concrete_table(model), ss);
  t.bonds0 = t.sim->create_bonds(model.bonding);
  t.sim->reorder_particles();
  RigSettings<double> rs;
  rs.strain_rate = 5;
  rs.area = pi<double> * 0.25 * 0.016 * 0.016;
  t.rig = std::make_unique<CompressionRig<ConcreteSimulation>>(
      *t.sim, Protocol::cyclic(2e-3, {0.5, 1.0, 1.5, 2.0, 3.0}, 0.5e6), rs, model.platen);
  fixtures::set_threads(threads);
  Result r;
  ProtocolRun pr;
  protocol_start(t, pr);
  protocol_steps(t, pr, 200, {}, [&] {
    if (compact_every_step) (void)std::as_const(*t.sim).bonds();
#if defined(BDEM_SIMULATION_HAS_DEAD_BOND_ROWS)
    r.most_dead = std::max(r.most_dead, t.sim->stored_bonds().dead_rows());
#endif
    return true;
  });
  protocol_record(t, pr, {});
  r.rows = std::move(pr.rows);
  r.cycles = analyse_cycles(r.rows);
  r.broken = t.sim->bonds().broken.size();
#if defined(BDEM_SIMULATION_HAS_DEAD_BOND_ROWS)
  CHECK(t.sim->stored_bonds().dead_rows() == 0);  // (bonds() compacted them)
#endif
  fixtures::set_threads(1);
  return r;
}

// The values of a run, one line per curve row ("row ...") and per cycle
// ("cycle ..."), at full precision.
std::string text_of(const Result& r) {
  std::ostringstream out;
  char buffer[32];
  auto line = [&](const char* kind, const std::vector<double>& v) {
    out << kind;
    for (double x : v) {
      std::snprintf(buffer, sizeof buffer, " %.17g", x);
      out << buffer;
    }
    out << '\n';
  };
  for (const auto& row : r.rows) line("row", curve_values(row));
  for (const auto& c : r.cycles) line("cycle", cycle_values(c));
  return out.str();
}

bool same_bits(const Result& a, const Result& b) {
  auto same = [](const std::vector<double>& x, const std::vector<double>& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0;
  };
  if (a.rows.size() != b.rows.size() || a.cycles.size() != b.cycles.size()) return false;
  for (std::size_t k = 0; k < a.rows.size(); ++k)
    if (!same(curve_values(a.rows[k]), curve_values(b.rows[k]))) return false;
  for (std::size_t k = 0; k < a.cycles.size(); ++k)
    if (!same(cycle_values(a.cycles[k]), cycle_values(b.cycles[k]))) return false;
  return true;
}

// The new run against the reference: the largest relative difference of
// the rows before the first breakage, of all rows, and of the cycles.
void compare(const Result& r, const std::string& file) {
  std::ifstream in(file);
  CHECK(bool(in));
  std::vector<std::vector<double>> rows, cycles;
  for (std::string text; std::getline(in, text);) {
    std::istringstream line(text);
    std::string kind;
    line >> kind;
    std::vector<double> v;
    for (double x; line >> x;) v.push_back(x);
    (kind == "row" ? rows : cycles).push_back(v);
  }
  CHECK(rows.size() == r.rows.size() && cycles.size() == r.cycles.size());
  if (rows.size() != r.rows.size() || cycles.size() != r.cycles.size()) return;
  auto relative = [](const std::vector<double>& a, const std::vector<double>& b) {
    double worst = 0;
    if (a.size() != b.size()) return 1.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      const double scale = std::max(std::abs(a[k]), std::abs(b[k]));
      if (scale > 0) worst = std::max(worst, std::abs(a[k] - b[k]) / scale);
    }
    return worst;
  };
  const std::size_t intact0 = r.rows.front().intact_bonds;
  double before_break = 0, all_rows = 0, cycle_rows = 0;
  std::size_t first_break = r.rows.size();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double d = relative(rows[k], curve_values(r.rows[k]));
    if (first_break == r.rows.size() && r.rows[k].intact_bonds < intact0) first_break = k;
    if (k < first_break) before_break = std::max(before_break, d);
    all_rows = std::max(all_rows, d);
  }
  for (std::size_t k = 0; k < cycles.size(); ++k)
    cycle_rows = std::max(cycle_rows, relative(cycles[k], cycle_values(r.cycles[k])));
  std::printf("against the reference: %zu rows (first breakage at row %zu), %zu cycles; largest relative "
              "difference %.3g before the first breakage, %.3g in all rows, %.3g in the cycles\n",
              rows.size(), first_break, cycles.size(), before_break, all_rows, cycle_rows);
  CHECK(first_break > 0 && first_break < r.rows.size());
  CHECK(before_break <= 1e-9);
  CHECK(all_rows <= 1e-6);
  CHECK(cycle_rows <= 1e-6);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--write-reference") {
    const Result r = run(ForceScheme::direct, 1);
    std::ofstream(argv[2]) << text_of(r);
    std::printf("%zu rows, %zu cycles, %zu bonds broken: %s\n", r.rows.size(), r.cycles.size(), r.broken,
                argv[2]);
    return 0;
  }
#if defined(BDEM_SIMULATION_HAS_DEAD_BOND_ROWS)
  store_rows();
#endif
  const Result one = run(ForceScheme::direct, 1);
  std::printf("one thread: %zu rows, %zu cycles, %zu bonds broken, at most %zu dead rows standing\n",
              one.rows.size(), one.cycles.size(), one.broken, one.most_dead);
  CHECK(one.broken > 50 && one.cycles.size() >= 2);
#if defined(BDEM_SIMULATION_HAS_DEAD_BOND_ROWS)
  CHECK(one.most_dead > 0);  // (rows died where they stood)
#endif
  for (auto [scheme, name] : {std::pair{ForceScheme::gather, "gather"}, std::pair{ForceScheme::owned, "owned"},
                              std::pair{ForceScheme::automatic, "automatic"}}) {
    const Result two = run(scheme, 2);
    const bool same = same_bits(one, two);
    std::printf("two threads, %s: %s\n", name, same ? "bit-identical" : "DIFFERENT");
    CHECK(same);
    CHECK(two.most_dead == one.most_dead);
  }
  const Result compacted = run(ForceScheme::direct, 1, true);
  std::printf("one thread, compacted after every step: %s\n",
              same_bits(one, compacted) ? "bit-identical" : "DIFFERENT");
  CHECK(same_bits(one, compacted));
  CHECK(compacted.most_dead <= one.most_dead);
  compare(one, (std::filesystem::path(__FILE__).parent_path() / "data" / "removed_bonds" / "reference.txt").string());
  return check::report("test_removed_bond_rows");
}
