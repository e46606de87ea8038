// Compile-time contract: the shipped searches model bdem::NeighbourSearch,
// and types that break the contract are rejected.
#include <bdem/search/brute_force.hpp>
#include <bdem/search/cell_grid.hpp>
#include <bdem/search/concepts.hpp>
#ifdef BDEM_HAS_CGAL
#include <bdem/search/cgal_kd_tree.hpp>
#endif

#include <span>
#include <vector>

namespace {

using bdem::PairList;
using bdem::Vec3;

static_assert(bdem::NeighbourSearch<bdem::BruteForceSearch<double>>);
static_assert(bdem::NeighbourSearch<bdem::BruteForceSearch<float>>);
static_assert(bdem::NeighbourSearch<bdem::CellGridSearch<double>>);
static_assert(bdem::NeighbourSearch<bdem::CellGridSearch<float>>);
static_assert(bdem::NeighbourSearch<bdem::CellGridSearch<>>);
#ifdef BDEM_HAS_CGAL
static_assert(bdem::NeighbourSearch<bdem::CgalKdTreeSearch<double>>);
static_assert(bdem::NeighbourSearch<bdem::CgalKdTreeSearch<float>>);
#endif

// A conforming plug-in written outside the library.
struct Mine {
  using Scalar = double;
  void find_pairs(std::span<const Vec3<double>>, std::span<const double>, double, double,
                  PairList&) {}
};
static_assert(bdem::NeighbourSearch<Mine>);

struct MissingScalar {
  void find_pairs(std::span<const Vec3<double>>, std::span<const double>, double, double,
                  PairList&) {}
};
static_assert(!bdem::NeighbourSearch<MissingScalar>);

struct MissingFindPairs {
  using Scalar = double;
};
static_assert(!bdem::NeighbourSearch<MissingFindPairs>);

struct TakesVectors {  // containers instead of spans: spans do not convert
  using Scalar = double;
  void find_pairs(const std::vector<Vec3<double>>&, const std::vector<double>&, double, double,
                  PairList&) {}
};
static_assert(!bdem::NeighbourSearch<TakesVectors>);

struct WrongOutput {  // writes into something that is not a PairList
  using Scalar = double;
  void find_pairs(std::span<const Vec3<double>>, std::span<const double>, double, double,
                  std::vector<int>&) {}
};
static_assert(!bdem::NeighbourSearch<WrongOutput>);

struct MissingMargin {
  using Scalar = double;
  void find_pairs(std::span<const Vec3<double>>, std::span<const double>, double, PairList&) {}
};
static_assert(!bdem::NeighbourSearch<MissingMargin>);

struct ScalarMismatch {  // declares float but reads double positions
  using Scalar = float;
  void find_pairs(std::span<const Vec3<double>>, std::span<const double>, double, double,
                  PairList&) {}
};
static_assert(!bdem::NeighbourSearch<ScalarMismatch>);

struct NotDefaultConstructible {
  using Scalar = double;
  explicit NotDefaultConstructible(int) {}
  void find_pairs(std::span<const Vec3<double>>, std::span<const double>, double, double,
                  PairList&) {}
};
static_assert(!bdem::NeighbourSearch<NotDefaultConstructible>);

}  // namespace

int main() { return 0; }
