// Bonding by Eq. 1 (MODEL.md 2.1) on hand-built configurations whose bonded
// pair set is known: at the 1 + gamma threshold (bonded), just outside (not),
// inside, aggregate-aggregate excluded, and a third phase through the table.
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <numbers>
#include <set>
#include <tuple>

using namespace bdem;
using Vec = Vec3<double>;
using Table = fixtures::ElasticTable;

int main() {
  // Radii 0.5 and gamma 0.25: the threshold distance 1.25 is exact in binary.
  const double gamma = 0.25;
  Table table({"aggregate", "mortar", "fibre"});
  const PhaseId A = 0, M = 1, F = 2;
  table.set_no_bond(A, A);
  table.set_bond(A, M, {2e9, 0.3});  // ITZ
  table.set_bond(M, M, {3e9, 0.3});
  table.set_bond(M, F, {9e9, 0.3});
  table.set_no_bond(A, F);
  table.set_no_bond(F, F);
  table.set_contact_all({1e9, 0.5, 0.5});
  CHECK(table.pair_count() == 6);
  CHECK(table.pair(A, M) == table.pair(M, A));
  CHECK(table.pair_name(table.pair(M, A)) == "aggregate-mortar");

  ParticleStore<double> p;
  std::set<std::tuple<Index, Index, PairIndex>> expected;
  auto pair_at = [&](PhaseId a, PhaseId b, double distance, double ra, double rb, bool bonded, double x0) {
    // Offset groups across y so that the x difference is exactly `distance`.
    const Index i = p.add(Vec(0, x0, 0), ra, 2400, a);
    const Index j = p.add(Vec(distance, x0, 0), rb, 2400, b);
    if (bonded) expected.insert({i, j, table.pair(a, b)});
  };
  pair_at(M, M, 1.25, 0.5, 0.5, true, 0);                      // exactly at 1 + gamma
  pair_at(M, M, std::nextafter(1.25, 2.0), 0.5, 0.5, false, 10);  // one ulp outside
  pair_at(M, M, 1.0, 0.5, 0.5, true, 20);                      // touching
  pair_at(M, M, 0.9, 0.5, 0.5, true, 30);                      // overlapping
  pair_at(A, A, 1.0, 0.5, 0.5, false, 40);                     // aggregate-aggregate: never
  pair_at(A, M, 1.25, 0.5, 0.5, true, 50);                     // ITZ at the threshold
  pair_at(A, M, 1.3, 0.5, 0.5, false, 60);                     // ITZ outside
  pair_at(M, F, 1.0, 0.5, 0.5, true, 70);                      // third phase, bonded
  pair_at(A, F, 1.0, 0.5, 0.5, false, 80);                     // third phase, not bonded
  pair_at(A, M, 3.0, 2.0, 0.5, true, 90);                      // size ratio 4, |d|/(ra+rb) = 1.2

  Simulation<fixtures::ElasticModel> sim(p, table);
  const auto n = sim.create_bonds({gamma, 1.0});
  const auto& b = sim.bonds();
  std::set<std::tuple<Index, Index, PairIndex>> found;
  for (std::size_t k = 0; k < b.size(); ++k) found.insert({b.i[k], b.j[k], b.pair[k]});
  std::printf("bonds created: %zu, expected %zu\n", n, expected.size());
  CHECK(n == expected.size());
  CHECK(found == expected);

  // Geometry of the last bond (ra = 2, rb = 0.5): L0, A = pi (lambda min r)^2, contact point.
  const std::size_t last = b.size() - 1;
  CHECK_REL(b.length0[last], 3.0, 1e-15);
  CHECK_REL(b.area[last], std::numbers::pi * 0.25, 1e-15);
  CHECK_REL(b.branch_i[last], 0.8, 1e-15);

  // lambda_b scales the bond radius.
  Simulation<fixtures::ElasticModel> thin(p, table);
  thin.create_bonds({gamma, 0.5});
  CHECK_REL(thin.bonds().area[0], std::numbers::pi * 0.0625, 1e-15);
  return check::report("bonding");
}
