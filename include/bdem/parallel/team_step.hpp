#pragma once
// What the two team executors (gather_team.hpp, owned_team.hpp) share: one
// step's forces, boundaries and (with a block-wise integrator) the
// integration in one parallel region. Bonds and the contacts of the step's
// active list run side by side, then (only in a step that broke bonds) one
// thread records the breakages and evaluates the contacts they free, then
// every particle gathers its forces, one thread runs the boundaries, and
// the team integrates. Three waits (SpinBarrier) in a step without
// breakage (after the pass, and around the boundaries), besides the
// region's own fork and join (or the region loop's two waits,
// team_region.hpp); one when every boundary acts in runs (each thread runs
// them on its own particles) and then only sums them
// (BoundaryCalls::sums_only): the team then integrates at once, and the
// sums run after the join.
#include <bdem/core/error.hpp>
#include <bdem/parallel/threads.hpp>
#include <bdem/engine/phase_timer.hpp>
#include <bdem/parallel/executor.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <optional>
#include <vector>

namespace bdem {

// CSR over particles of (item << 1 | side), side 1: the particle is j;
// entries in item order (of `subset` when given), so a gather adds exactly
// as the scatter does. `fill` is scratch.
inline void build_incidence(std::size_t particles, const std::vector<Index>& i,
                            const std::vector<Index>& j, const std::vector<Index>* subset,
                            std::vector<Index>& offsets, std::vector<Index>& entries,
                            std::vector<Index>& fill) {
  const std::size_t m = subset ? subset->size() : i.size();
  require(m < (std::size_t(1) << 31), "interaction count", m,
          "must be below 2^31 for the parallel force gather");
  offsets.assign(particles + 1, 0);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t c = subset ? (*subset)[k] : k;
    ++offsets[i[c] + 1];
    ++offsets[j[c] + 1];
  }
  for (std::size_t p = 0; p < particles; ++p) offsets[p + 1] += offsets[p];
  entries.resize(offsets[particles]);
  fill.assign(offsets.begin(), offsets.end() - 1);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t c = subset ? (*subset)[k] : k;
    entries[fill[i[c]]++] = Index(c << 1);
    entries[fill[j[c]]++] = Index(c << 1 | 1);
  }
}

// The blocks each thread of a team works on. Particles are split into
// contiguous runs of blocks; a thread takes the bond (contact) blocks
// whose first interaction has its particle i in the thread's run, so the
// particles a thread integrates are mostly those whose bonds it evaluated
// and whose forces it gathers (fewer cache lines move between cores each
// step). Which thread runs a block does not change any result: every block
// writes its own outputs and partial sums.
struct TeamShare {
  std::array<std::size_t, 2> particle_blocks{}, bond_blocks{}, contact_blocks{};
  // The particles t gathers, scans and integrates: its particle blocks,
  // or in the owned pass those whose forces it adds (their lines are in
  // its cache, and it reads their positions in the next step's pass).
  std::array<std::size_t, 2> owned_particles{};
  bool operator==(const TeamShare&) const = default;
};

template <class Model>
class TeamForcePass {
public:
  using S = typename Model::Scalar;
  using Integrator = typename Model::Integrator;

  // What one team step carries from its start (serial) through the
  // region (every thread) to its finish (serial).
  struct Step {
    ForcePassParts<Model> f;
    int threads = 1;
    bool timed = false, late_boundaries = false;
    std::size_t n = 0, nb = 0, bond_blocks = 0, particle_blocks = 0, contact_blocks = 0;
    std::chrono::steady_clock::time_point t_bonds{}, t_forces{}, t_boundaries{}, t_gathered{};
    int broke = 0;  // (set inside the region only, atomically)
    // (timed: the breakage work in the start, between the passes and in the
    // boundaries' thread, PhaseTimes::breakage)
    double breakage_start_s = 0, breakage_mid_s = 0, breakage_compact_s = 0;
    std::uint64_t stamp = 0;  // (of the owned pass: its halo copies are ready once they carry it)
  };

protected:
  // advance_block(..., partial, terms): each particle's terms (integrate_run).
  static constexpr bool integrator_has_terms = requires(
      ParticleStore<S>& p, S dt, const IntegratorSettings<S>& set, std::size_t k, S* terms) {
    Integrator::advance_block(p, dt, set, k, k, terms, terms);
  };
  static constexpr bool integrator_has_blocks = requires(
      ParticleStore<S>& p, S dt, const IntegratorSettings<S>& set, std::size_t k, S* partial) {
    Integrator::advance_block(p, dt, set, k, k, partial);
    { Integrator::reduce(partial, k) } -> std::same_as<StepReport<S>>;
  };

  // The serial start every team step shares: the contacts' lists and
  // incidence, the rows and sums of the step.
  Step begin(ForcePassParts<Model>& f) {
    Step s{f};
    const int threads = s.threads = f.threads;
    s.timed = f.times != nullptr;
    s.n = f.particles.size();
    if (f.refresh_contacts() || incidence_version_ != f.contact_pass.version() || !incidence_built_) {
      build_incidence(s.n, f.contacts.i, f.contacts.j, &f.contact_pass.active(), contact_offsets_,
                      contact_entries_, fill_);
      incidence_version_ = f.contact_pass.version();
      incidence_built_ = true;
    }
    s.nb = f.bonds.size();
    s.bond_blocks = block_count(s.nb);
    f.bond_pass.partials().resize(2 * s.bond_blocks);
    f.bond_pass.prepare(f.bonds);
    contact_rows_.resize(f.contacts.size());
    if (broken_.size() < std::size_t(threads)) broken_.resize(std::size_t(threads));
    for (auto& list : broken_)
      if (!list.empty()) list.clear();  // (not a write to a line another thread reads, when empty)
    s.particle_blocks = block_count(s.n);
    s.contact_blocks = block_count(f.contact_pass.active().size());
    integrator_partial_.resize(4 * s.particle_blocks);
    f.breakage.clear();
    if (integrator_tails_.size() < std::size_t(threads)) integrator_tails_.resize(std::size_t(threads));
    if (f.boundaries.runs) f.boundaries.prepare_runs(f.boundaries.engine, std::size_t(threads));
    s.late_boundaries = threads > 1 && f.boundaries.sums_only;
    return s;
  }
  // The shares by particle blocks (scratch_; share_blocks() publishes them).
  void compute_shares(const Step& s) {
    const std::size_t T = std::size_t(s.threads), particle_blocks = s.particle_blocks;
    const auto& B = s.f.bonds;
    const auto& active = s.f.contact_pass.active();
    scratch_.assign(T, TeamShare{});
    // First block of an interaction list whose first item's particle i is
    // at or past `first_particle`; when the list is not sorted by i (no
    // reordering) and that would leave the threads unequal shares, the even
    // split by count instead.
    auto split = [T](const Index* item_i, std::size_t blocks, std::size_t t,
                     std::size_t first_particle, auto item_at) {
      const std::size_t even = (t + 1) * blocks / T;
      std::size_t k = 0;
      while (k < blocks && item_i[item_at(k * reduction_block)] < first_particle) ++k;
      const std::size_t slack = std::max<std::size_t>(1, blocks / (8 * T));
      return (k + slack < even || k > even + slack) ? even : k;
    };
    auto bond_at = [](std::size_t b) { return b; };
    auto contact_at = [&](std::size_t a) { return std::size_t(active[a]); };
    std::size_t b = 0, c = 0;
    for (std::size_t t = 0; t < T; ++t) {
      TeamShare& share = scratch_[t];
      share.particle_blocks = {t * particle_blocks / T, (t + 1) * particle_blocks / T};
      share.bond_blocks[0] = b;
      share.contact_blocks[0] = c;
      if (t + 1 < T) {
        const std::size_t next = share.particle_blocks[1] * reduction_block;
        b = std::max(b, split(B.i.data(), s.bond_blocks, t, next, bond_at));
        c = std::max(c, split(s.f.contacts.i.data(), s.contact_blocks, t, next, contact_at));
      } else {
        b = s.bond_blocks;
        c = s.contact_blocks;
      }
      share.bond_blocks[1] = b;
      share.contact_blocks[1] = c;
      share.owned_particles = {std::min(s.n, share.particle_blocks[0] * reduction_block),
                               std::min(s.n, share.particle_blocks[1] * reduction_block)};
    }
  }
  // Each thread's share (share_, rewritten only when it changes: the other
  // threads read it every step).
  void share_blocks() {
    if (scratch_ != share_) share_ = scratch_;
  }

  void contacts(Step& s, std::size_t k) {
    const auto& active = s.f.contact_pass.active();
    s.f.template contact_block<false>(active.data(), k * reduction_block,
                                      std::min(active.size(), (k + 1) * reduction_block),
                                      contact_rows_.rows());
  }
  // One thread, once every thread is past the bonds and contacts: the
  // breakages in bond order, their record, and the contacts they free.
  void breakage(Step& s) {
    const auto t0 = s.timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
    auto& f = s.f;
    auto& breaks = f.breakage.list();
    breaks.clear();
    for (const auto& list : broken_) breaks.insert(breaks.end(), list.begin(), list.end());
    previous_active_ = f.contact_pass.active();
    f.record_breakage();
    if (f.refresh_contacts() || incidence_version_ != f.contact_pass.version()) {
      build_incidence(s.n, f.contacts.i, f.contacts.j, &f.contact_pass.active(), contact_offsets_,
                      contact_entries_, fill_);
      incidence_version_ = f.contact_pass.version();
    }
    freed_.clear();
    const auto& active = f.contact_pass.active();
    std::set_difference(active.begin(), active.end(), previous_active_.begin(),
                        previous_active_.end(), std::back_inserter(freed_));
    f.template contact_block<false>(freed_.data(), 0, freed_.size(), contact_rows_.rows());
    if (s.timed)
      s.breakage_mid_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  // Each particle's forces from the per-interaction rows, in interaction
  // order: bonds then contacts (WithBonds = false: the contacts only, added
  // to the bond forces the owned pass left in the particle arrays).
  template <bool WithBonds>
  BDEM_FLATTEN void gather_block(Step& s, std::size_t p0, std::size_t p1, const Index* bo = nullptr,
                                 const Index* be = nullptr, const ForceRows<S>& bond = {}) {
    Vec3<S>* const force = s.f.particles.force.data();
    Vec3<S>* const torque = s.f.particles.torque.data();
    const Vec3<S>* const bf = bond.force;
    const Vec3<S>* const bti = bond.torque_i;
    const Vec3<S>* const btj = bond.torque_j;
    const Index* const co = contact_offsets_.data();
    const Index* const ce = contact_entries_.data();
    const Vec3<S>* const cf = contact_rows_.force.data();
    const Vec3<S>* const cti = contact_rows_.torque_i.data();
    const Vec3<S>* const ctj = contact_rows_.torque_j.data();
    const std::uint8_t* const touching = s.f.contacts.touching.data();
    for (std::size_t p = p0; p < p1; ++p) {
      Vec3<S> f = Vec3<S>::Zero(), t = Vec3<S>::Zero();
      if constexpr (!WithBonds) {
        if (co[p] == co[p + 1]) continue;
        f = force[p];
        t = torque[p];
      }
      if constexpr (WithBonds)
        for (Index k = bo[p]; k < bo[p + 1]; ++k) {
          const Index e = be[k], b = e >> 1;
          if (e & 1) {
            f += bf[b];
            t += btj[b];
          } else {
            f -= bf[b];
            t -= bti[b];
          }
        }
      for (Index k = co[p]; k < co[p + 1]; ++k) {
        const Index e = ce[k], c = e >> 1;
        if (!touching[c]) continue;
        if (e & 1) {
          f += cf[c];
          t += ctj[c];
        } else {
          f -= cf[c];
          t -= cti[c];
        }
      }
      force[p] = f;
      torque[p] = t;
    }
  }
  // One thread: the books and the bond rows as the one-thread path leaves
  // them before the boundaries run (same sums in the same order), then the
  // boundaries.
  void boundaries(Step& s) {
    auto& f = s.f;
    if (s.timed) s.t_forces = std::chrono::steady_clock::now();
    f.book_bonds(s.bond_blocks);
    f.book_contacts();
    if (!f.breakage.empty()) {
      using clock = std::chrono::steady_clock;
      const auto t0 = s.timed ? clock::now() : clock::time_point{};
      f.compact_breakage();
      if (s.timed)
        s.breakage_compact_s = std::chrono::duration<double>(clock::now() - t0).count();
    }
    f.boundaries.apply(f.boundaries.engine);
    if (s.timed) s.t_boundaries = std::chrono::steady_clock::now();
  }
  // Thread t's run [p0, p1) of particles: whole blocks write their sums;
  // a run that begins inside a block (another thread began it) keeps its
  // particles' terms one by one, added to that block's sums in particle
  // order after the team (append_integrator_tail): the one-thread sums.
  void integrate_run(Step& s, std::size_t t, std::size_t p0, std::size_t p1) {
    if constexpr (integrator_has_blocks) {
      auto& P = s.f.particles;
      const S dt = s.f.dt();
      auto& tail = integrator_tails_[t];  // (t's own: resized by t only)
      std::size_t q = p0;
      if (q >= p1 || q % reduction_block == 0) tail.clear();
      if (q < p1 && q % reduction_block != 0) {
        const std::size_t e = std::min(p1, (q / reduction_block + 1) * reduction_block);
        tail.resize(4 * (e - q));
        if constexpr (integrator_has_terms) {
          Integrator::advance_block(P, dt, s.f.integ, q, e, nullptr, tail.data());
        } else {
          for (std::size_t r = q; r < e; ++r)
            Integrator::advance_block(P, dt, s.f.integ, r, r + 1, &tail[4 * (r - q)]);
        }
        q = e;
      }
      while (q < p1) {
        const std::size_t k = q / reduction_block, e = std::min(p1, (k + 1) * reduction_block);
        Integrator::advance_block(P, dt, s.f.integ, q, e, &integrator_partial_[4 * k]);
        q = e;
      }
    } else {
      (void)s, (void)t, (void)p0, (void)p1;
    }
  }
  // The end of thread t's step after its gather: the boundaries' run on
  // its particles, the boundaries (one thread, between two waits, unless
  // they only sum their runs: then after the region) and the integration.
  void after_gather(Step& s, std::size_t t, std::size_t p0, std::size_t p1) {
    const unsigned threads = unsigned(s.threads);
    boundary_run(s, t, p0, p1);
    if (!s.late_boundaries) {
      barrier_.wait(threads);
      if (t == 0) boundaries(s);
      barrier_.wait(threads);
    } else if (s.timed && t == 0) {
      s.t_gathered = std::chrono::steady_clock::now();
    }
    integrate_run(s, t, p0, p1);
  }
  // The boundaries' run t on particles [p0, p1) (their forces complete).
  static void boundary_run(Step& s, std::size_t t, std::size_t p0, std::size_t p1) {
    if (s.f.boundaries.runs) s.f.boundaries.apply_run(s.f.boundaries.engine, t, p0, p1);
  }
  // The serial end: the boundaries left for after the region, the
  // integrator's sums in block order, the clock of the step.
  StepReport<S> end(Step& s, PhaseClock& clock) {
    const std::size_t threads = std::size_t(s.threads);
    if (threads > 1 && s.late_boundaries) boundaries(s);
    StepReport<S> report;
    if constexpr (integrator_has_blocks) {
      for (std::size_t t = 1; t < threads; ++t) append_integrator_tail(t);
      report = Integrator::reduce(integrator_partial_.data(), s.particle_blocks);
    } else {
      report = Integrator::advance(s.f.particles, s.f.dt(), s.f.integ);
    }
    if (s.timed) {
      PhaseTimes& times = *s.f.times;
      clock.split(PhaseTimes::bonds, s.t_bonds, PhaseTimes::contacts);
      // (split put everything after t_bonds into contacts: move the
      // boundaries and the integration to their own phases.)
      const double boundary_s = std::chrono::duration<double>(s.t_boundaries - s.t_forces).count();
      // (after t_boundaries, or, with the boundaries run last, after the
      // gather and run of thread 0 less the boundaries)
      const auto now = std::chrono::steady_clock::now();
      const double rest_s =
          s.t_gathered != decltype(s.t_gathered){}
              ? std::chrono::duration<double>(now - s.t_gathered).count() - boundary_s
              : std::chrono::duration<double>(now - s.t_boundaries).count();
      times.seconds[PhaseTimes::contacts] -= boundary_s + rest_s + s.breakage_mid_s;
      times.seconds[PhaseTimes::boundaries] += boundary_s - s.breakage_compact_s;
      times.seconds[PhaseTimes::integrate] += rest_s;
      times.seconds[PhaseTimes::bonds] -= s.breakage_start_s;
      times.seconds[PhaseTimes::breakage] +=
          s.breakage_start_s + s.breakage_mid_s + s.breakage_compact_s;
    }
    return report;
  }

  // Runs a step of s.threads (one: in the calling thread) with `alone` and
  // `thread(t)` of the executor.
  template <class Alone, class Thread>
  static void run(Step& s, Alone&& alone, [[maybe_unused]] Thread&& thread) {
    if (s.threads > 1) {
#ifdef _OPENMP
#pragma omp parallel num_threads(s.threads)
      thread(std::size_t(omp_get_thread_num()));
#endif
    } else {
      alone();
    }
  }

  std::vector<TeamShare> share_, scratch_;
  std::vector<std::vector<PendingBreak<S>>> broken_;  // per thread, in bond order
  ForceColumns<S> contact_rows_;
  std::vector<Index> contact_offsets_, contact_entries_, fill_;
  std::vector<Index> previous_active_, freed_;
  std::vector<S> integrator_partial_;
  std::vector<std::vector<S>> integrator_tails_;  // (integrate_run)
  SpinBarrier barrier_;  // (the team step's waits)

private:
  // The terms of thread t's first particles (integrate_run) added to the
  // sums of the block they belong to, after those of the threads before t.
  void append_integrator_tail(std::size_t t) {
    const std::vector<S>& tail = integrator_tails_[t];
    if (tail.empty()) return;
    S* sums = &integrator_partial_[4 * (share_[t].owned_particles[0] / reduction_block)];
    for (std::size_t r = 0; r < tail.size(); r += 4) {
      sums[0] += tail[r];
      sums[1] += tail[r + 1];
      sums[2] += tail[r + 2];
      sums[3] = std::max(sums[3], tail[r + 3]);
    }
  }

  std::uint64_t incidence_version_ = 0;
  bool incidence_built_ = false;
};

}  // namespace bdem
