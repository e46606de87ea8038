#pragma once
// The two-pass force executor: pass 1 (bond-centric) writes each bond's
// force and the two torques into per-bond rows, and each active contact
// its own; pass 2 (particle-centric) lets every particle sum its own
// contributions through an incidence list kept in bond order (then
// candidate order): the same additions in the same order as the one-thread
// scatter, so forces, positions and every output are bit-identical for any
// thread count. Runs on any number of threads (ForceScheme::gather).
#include <bdem/parallel/threads.hpp>
#include <bdem/parallel/executor.hpp>
#include <bdem/parallel/team_step.hpp>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace bdem {

template <class Model>
class GatherTeam : public TeamForcePass<Model> {
  using Base = TeamForcePass<Model>;

public:
  using S = typename Model::Scalar;
  using Step = typename Base::Step;

  Step start(ForcePassParts<Model>& f) {
    double rebuilt_s = 0;  // (timed: the incidence of rows a breakage removed)
    if (!incidence_built_ || incidence_rows_ != f.bond_rows) {
      const auto t0 = std::chrono::steady_clock::now();
      build_incidence(f.particles.size(), f.bonds.i, f.bonds.j, nullptr, bond_offsets_, bond_entries_,
                      this->fill_);
      if (f.times && incidence_built_ && f.breakage.rows_removed == f.bond_rows)
        rebuilt_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      incidence_rows_ = f.bond_rows;
      incidence_built_ = true;
    }
    Step s = this->begin(f);
    s.breakage_start_s = rebuilt_s;
    bond_rows_.resize(s.nb);
    if (s.threads > 1) {
      this->compute_shares(s);
      this->share_blocks();
    }
    return s;
  }

  // Thread t's part of a team step, inside a region of s.threads.
  void thread(Step& s, std::size_t t) {
#ifdef _OPENMP
    const unsigned threads = unsigned(s.threads);
    auto& broken = this->broken_[t];
    const TeamShare& mine = this->share_[t];
    for (std::size_t k = mine.bond_blocks[0]; k < mine.bond_blocks[1]; ++k) bonds(s, k, broken);
    if (!broken.empty()) {
#pragma omp atomic write
      s.broke = 1;
    }
    if (s.timed) {
      this->barrier_.wait(threads);
      if (t == 0) s.t_bonds = std::chrono::steady_clock::now();
    }
    for (std::size_t k = mine.contact_blocks[0]; k < mine.contact_blocks[1]; ++k) this->contacts(s, k);
    this->barrier_.wait(threads);
    int any;
#pragma omp atomic read
    any = s.broke;
    if (any) {
      if (t == 0) this->breakage(s);
      this->barrier_.wait(threads);
    }
    const std::size_t p0 = mine.owned_particles[0], p1 = mine.owned_particles[1];
    gather(s, p0, p1);
    this->after_gather(s, t, p0, p1);
#else
    (void)s, (void)t;
#endif
  }

  StepReport<S> finish(Step& s, PhaseClock& clock) { return this->end(s, clock); }

  StepReport<S> step(ForcePassParts<Model>& f, PhaseClock& clock) {
    Step s = start(f);
    this->run(s, [&] { alone(s); }, [&](std::size_t t) { thread(s, t); });
    return finish(s, clock);
  }

private:
  void bonds(Step& s, std::size_t k, std::vector<PendingBreak<S>>& broken) {
    s.f.template bond_block<BondDelivery::arrays>(k * reduction_block,
                                                  std::min(s.nb, (k + 1) * reduction_block),
                                                  s.f.bond_pass.partial(k), broken, {bond_rows_.rows()});
  }
  void gather(Step& s, std::size_t p0, std::size_t p1) {
    this->template gather_block<true>(s, p0, p1, bond_offsets_.data(), bond_entries_.data(),
                                      bond_rows_.rows());
  }
  // A team step of one thread.
  void alone(Step& s) {
    for (std::size_t k = 0; k < s.bond_blocks; ++k) bonds(s, k, this->broken_[0]);
    if (s.timed) s.t_bonds = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < s.contact_blocks; ++k) this->contacts(s, k);
    if (!this->broken_[0].empty()) this->breakage(s);
    gather(s, 0, s.n);
    this->boundary_run(s, 0, 0, s.n);
    this->boundaries(s);
    this->integrate_run(s, 0, 0, s.n);
  }

  ForceColumns<S> bond_rows_;
  std::vector<Index> bond_offsets_, bond_entries_;
  std::uint64_t incidence_rows_ = 0;  // (the bond rows the incidence was built for)
  bool incidence_built_ = false;
};

}  // namespace bdem
