#pragma once
// The owned force executor (ForceScheme::owned): thread t owns a run of
// particles and adds every force on them itself, in bond order, so each
// particle sees the additions of the one-thread scatter in the same order,
// without per-bond rows and without any wait inside the force pass (the
// routes, ghosts and halo: owned_routes.hpp). The contacts go through rows
// and a gather, as in gather_team.hpp. A thread waits, before its first
// read of a halo row, for the threads that copy its halo rows.
#include <bdem/parallel/threads.hpp>
#include <bdem/parallel/executor.hpp>
#include <bdem/parallel/owned_routes.hpp>
#include <bdem/parallel/team_step.hpp>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace bdem {

template <class Model>
class OwnedTeam : public TeamForcePass<Model> {
  using Base = TeamForcePass<Model>;

public:
  using S = typename Model::Scalar;
  using Step = typename Base::Step;
  using Bonds = typename ForcePassParts<Model>::Bonds;

  // Whether the split moves towards equal thread times (false: the split
  // by particle blocks, or the one set).
  void set_rebalance(bool on) { rebalance_ = on; }
  // The split of the bond blocks between the threads (OwnedRoutes::set_split).
  void set_split(std::vector<std::size_t> split) { routes_.set_split(std::move(split)); }
  const std::vector<std::size_t>& split() const { return routes_.split(); }

  // (ForcePass runs one thread as SerialScatter or GatherTeam; alone, the
  // owned team of one thread owns every particle and bond)
  Step start(ForcePassParts<Model>& f) {
    Step s = this->begin(f);
    const std::size_t T = std::size_t(s.threads);
    this->compute_shares(s);
    routes_.apply_split(this->scratch_, s.n, f.bonds);
    this->share_blocks();
    if (busy_.size() < T) busy_.resize(T);
    if (halo_ready_.size() < T) halo_ready_.resize(T);
    // (timed: routes rebuilt for rows a breakage removed are breakage work)
    const bool after_removal =
        f.times && routed_rows_ != f.bond_rows && f.breakage.rows_removed == f.bond_rows;
    using clock = std::chrono::steady_clock;
    const auto t0 = after_removal ? clock::now() : clock::time_point{};
    routes_.route(this->share_, f.particles, f.bonds, f.bond_rows, f.step);
    routed_rows_ = f.bond_rows;
    if (after_removal)
      s.breakage_start_s = std::chrono::duration<double>(clock::now() - t0).count();
    s.stamp = ++halo_stamp_;
    return s;
  }

  // Thread t's part of a team step, inside a region of s.threads.
  void thread(Step& s, std::size_t t) {
#ifdef _OPENMP
    const unsigned threads = unsigned(s.threads);
    auto& broken = this->broken_[t];
    const TeamShare& mine = this->share_[t];
    auto busy_from = std::chrono::steady_clock::now();
    routes_.push_halo(s.f.particles, t);
    halo_ready_[t].set(s.stamp);
    bool awaited = false;
    auto await_halo = [&] {
      if (awaited) return;
      awaited = true;
      const auto from = std::chrono::steady_clock::now();
      for (std::size_t o : routes_.routes(t).halo_owners) halo_ready_[o].wait_for(s.stamp, threads);
      busy_from += std::chrono::steady_clock::now() - from;  // (not the wait)
    };
    bonds_and_contacts(s, t, broken, await_halo);
    busy_[t].seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - busy_from).count();
    if (!broken.empty()) {
#pragma omp atomic write
      s.broke = 1;
    }
    this->barrier_.wait(threads);
    if (s.timed && t == 0) s.t_bonds = std::chrono::steady_clock::now();
    int any;
#pragma omp atomic read
    any = s.broke;
    if (any) {
      if (t == 0) this->breakage(s);
      this->barrier_.wait(threads);
    }
    const std::size_t p0 = mine.owned_particles[0], p1 = mine.owned_particles[1];
    this->template gather_block<false>(s, p0, p1);
    this->after_gather(s, t, p0, p1);
#else
    (void)s, (void)t;
#endif
  }

  StepReport<S> finish(Step& s, PhaseClock& clock) {
    StepReport<S> report = this->end(s, clock);
    routes_.advanced(s.f.step + 1);  // (the step the ghosts are ready for)
    if (rebalance_) routes_.rebalance(std::size_t(s.threads), s.f.bonds.size(), busy_);
    return report;
  }

  StepReport<S> step(ForcePassParts<Model>& f, PhaseClock& clock) {
    Step s = start(f);
    this->run(s, [&] { thread(s, 0); }, [&](std::size_t t) { thread(s, t); });
    return finish(s, clock);
  }

private:
  // The owned pass of thread t; await_halo() before the first read of a
  // halo row.
  template <class AwaitHalo>
  void bonds_and_contacts(Step& s, std::size_t t, std::vector<PendingBreak<S>>& broken,
                          AwaitHalo&& await_halo) {
    auto& f = s.f;
    auto& r = routes_.routes(t);
    const TeamShare& mine = this->share_[t];
    BondPassTarget<S> to{{},
                         routes_.j_column(),
                         Ownership{Index(r.particles[0]), Index(r.particles[1])},
                         routes_.halo_from(),
                         routes_.halo_x(),
                         routes_.halo_v(),
                         routes_.halo_w()};
    for (std::size_t p = r.particles[0]; p < r.particles[1]; ++p) {
      f.particles.force[p].setZero();
      f.particles.torque[p].setZero();
    }
    S unused[2];
    std::vector<PendingBreak<S>> none;  // (a ghost records nothing)
    if (!r.ghosts_before.empty()) await_halo();
    f.template bond_block<BondDelivery::ghost>(0, r.ghosts_before.size(), unused, none, to,
                                               &r.ghosts_before);
    for (std::size_t k = mine.contact_blocks[0]; k < mine.contact_blocks[1]; ++k) this->contacts(s, k);
    for (std::size_t k = mine.bond_blocks[0]; k < mine.bond_blocks[1]; ++k) {
      if (k - mine.bond_blocks[0] == r.halo_block) await_halo();
      const std::size_t b0 = k * reduction_block, b1 = std::min(s.nb, (k + 1) * reduction_block);
      if (r.whole_block[k - mine.bond_blocks[0]])
        f.template bond_block<BondDelivery::direct>(b0, b1, f.bond_pass.partial(k), broken);
      else
        f.template bond_block<BondDelivery::owned>(b0, b1, f.bond_pass.partial(k), broken, to);
    }
    if (!r.ghosts_after.empty()) await_halo();
    f.template bond_block<BondDelivery::ghost>(0, r.ghosts_after.size(), unused, none, to,
                                               &r.ghosts_after);
  }

  // Seconds per thread in the owned pass since the last rebalance (a line
  // each: every thread adds to its own every step).
  struct alignas(64) BusyTime {
    double seconds = 0;
  };

  OwnedRoutes<S, Bonds> routes_;
  std::vector<BusyTime> busy_;
  std::vector<SpinFlag> halo_ready_;  // (thread t's halo copies of the step with that stamp are in place)
  std::uint64_t halo_stamp_ = 0;
  std::uint64_t routed_rows_ = 0;  // (the bond rows of the last route(): timing only)
  bool rebalance_ = true;
};

}  // namespace bdem
