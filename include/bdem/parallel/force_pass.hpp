#pragma once
// The force-pass executor a Simulation runs (settings.force_scheme): the
// one-thread scatter, the two-pass gather or the owned team, picked per
// step; with ForceScheme::automatic, one thread scatters, and where a team
// could run, a trial times both team executors and the one-thread scatter
// and keeps the fastest (SchemeTrial). Every choice gives the same bits.
#include <bdem/engine/phase_timer.hpp>
#include <bdem/engine/settings.hpp>
#include <bdem/parallel/executor.hpp>
#include <bdem/parallel/gather_team.hpp>
#include <bdem/parallel/owned_team.hpp>
#include <bdem/parallel/serial_scatter.hpp>
#include <bdem/parallel/threads.hpp>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace bdem {

// The automatic scheme's choice of executor for the steps a team could
// run: the gather team, the owned team or one thread (ForceScheme::direct,
// SerialScatter). All three run (bit-identical results) in rounds that take
// turns, gather, owned, one thread, and the one with the shortest median
// round is kept, a team only when it beats one thread by team_margin:
// which is faster depends on the sample and the machine (docs/PERFORMANCE.md,
// section 2), and on a machine whose cores are busy with other work a team
// can be many times slower than one thread ("Threads on a busy machine").
// A round's first step is not timed (it renews what the other executor
// left: the ghost copies, the cache). The trial runs over the first steps
// and again every retrial_interval steps: the first one sees the owned pass
// before its split is balanced, a noisy machine can mislead one trial (a
// first trial has kept the slower gather: docs/PERFORMANCE.md), and the
// load of the machine changes.
class SchemeTrial {
public:
  static constexpr std::uint32_t round = 16, rounds = 9;  // (3 rounds of each)
  static constexpr std::uint32_t retrial_interval = 16384;
  // A team is kept only when its median round is at least this fraction
  // shorter than one thread's: one thread waits for no other thread and
  // leaves the other cores to other work.
  static constexpr double team_margin = 0.05;

  // The executor kept, from the median seconds of a round of each.
  static ForceScheme choose(double gather_s, double owned_s, double one_thread_s) {
    const bool owned = owned_s < gather_s;
    const double team_s = owned ? owned_s : gather_s;
    if (!(team_s < (1 - team_margin) * one_thread_s)) return ForceScheme::direct;
    return owned ? ForceScheme::owned : ForceScheme::gather;
  }

  // The scheme chosen: gather, owned or direct (automatic while a trial runs).
  ForceScheme chosen() const { return choice_; }

  // The scheme of the next step a team could run.
  ForceScheme next() const {
    if (choice_ != ForceScheme::automatic) return choice_;
    return order[(trial_step_ / round) % 3];
  }

  // After each step a team could have run (on next()'s scheme), at `now`.
  void stepped(std::chrono::steady_clock::time_point now) {
    if (choice_ != ForceScheme::automatic) {
      if (++steps_since_choice_ < retrial_interval) return;
      choice_ = ForceScheme::automatic;
      trial_step_ = 0;
      for (auto& seconds : seconds_) seconds.clear();
      return;
    }
    const std::uint32_t k = trial_step_++, r = k / round;
    if (k % round == 0) round_start_ = now;
    if (k % round != round - 1) return;
    seconds_[r % 3].push_back(std::chrono::duration<double>(now - round_start_).count());
    if (r + 1 < rounds) return;
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    choice_ = choose(median(seconds_[0]), median(seconds_[1]), median(seconds_[2]));
    steps_since_choice_ = 0;
  }

private:
  static constexpr ForceScheme order[3] = {ForceScheme::gather, ForceScheme::owned,
                                           ForceScheme::direct};
  ForceScheme choice_ = ForceScheme::automatic;  // automatic: not chosen yet
  std::uint32_t trial_step_ = 0, steps_since_choice_ = 0;
  std::vector<double> seconds_[3];  // (the rounds of gather, owned, one thread)
  std::chrono::steady_clock::time_point round_start_{};
};

template <class Model>
class ForcePass {
public:
  using S = typename Model::Scalar;
  static_assert(ForcePassExecutor<SerialScatter<Model>, Model> &&
                ForcePassExecutor<GatherTeam<Model>, Model> && ForcePassExecutor<OwnedTeam<Model>, Model>);
  using TeamStep = typename TeamForcePass<Model>::Step;

  // Below this many bonds + contacts per thread the forces run on one thread.
  static constexpr std::size_t parallel_min_interactions = 2048;

  ForcePass() = default;
  ForcePass(ForceScheme scheme, bool rebalance) : scheme_(scheme) { owned_.set_rebalance(rebalance); }

  // The threads of the next step when `available` are at hand and the step
  // has `interactions` bonds and contacts (1: the one-thread scatter, too
  // few to share, or the automatic scheme's one thread). Asked for the step
  // that runs next: it notes whether the automatic scheme runs a step a
  // team could run on one thread (its trial counts that step).
  int threads(int available, std::size_t interactions) {
    one_thread_ = false;
    if (scheme_ == ForceScheme::direct) return 1;
    const int team = team_size_of(available, interactions, parallel_min_interactions);
    one_thread_ = team > 1 && scheme_ == ForceScheme::automatic && trial_.next() == ForceScheme::direct;
    return one_thread_ ? 1 : team;
  }

  // One step on f.threads threads.
  StepReport<S> step(ForcePassParts<Model>& f, PhaseClock& clock) {
    if (f.threads <= 1) {
      if (scheme_ == ForceScheme::gather) return gather_.step(f, clock);
      if (!one_thread_) return serial_.step(f, clock);
      // (the automatic scheme's one thread: the integrator's and the
      // boundaries' loops too, so that no team waits in the step)
      one_thread_ = false;
      StepReport<S> report;
      {
        const OneThreadScope one;
        report = serial_.step(f, clock);
      }
      trial_.stepped(std::chrono::steady_clock::now());
      return report;
    }
    TeamStep s = start(f);
#ifdef _OPENMP
#pragma omp parallel num_threads(s.threads)
    thread(s, std::size_t(omp_get_thread_num()));
#endif
    return finish(s, clock);
  }

  // A team step in parts, for a region that runs several (team_region.hpp):
  // start() on one thread, thread(t) on each, finish() on one.
  TeamStep start(ForcePassParts<Model>& f) {
    owned_step_ = f.threads > 1 && team_scheme() == ForceScheme::owned;
    return owned_step_ ? owned_.start(f) : gather_.start(f);
  }
  void thread(TeamStep& s, std::size_t t) {
    if (owned_step_)
      owned_.thread(s, t);
    else
      gather_.thread(s, t);
  }
  StepReport<S> finish(TeamStep& s, PhaseClock& clock) {
    const StepReport<S> report = owned_step_ ? owned_.finish(s, clock) : gather_.finish(s, clock);
    if (scheme_ == ForceScheme::automatic) trial_.stepped(std::chrono::steady_clock::now());
    return report;
  }

  // What automatic chose for the steps a team could run: gather, owned or
  // direct (one thread); automatic while a trial runs.
  ForceScheme team_scheme_chosen() const { return trial_.chosen(); }
  OwnedTeam<Model>& owned() { return owned_; }
  const OwnedTeam<Model>& owned() const { return owned_; }

private:
  ForceScheme team_scheme() const {
    if (scheme_ == ForceScheme::owned) return ForceScheme::owned;
    if (scheme_ != ForceScheme::automatic) return ForceScheme::gather;
    return trial_.next();  // (gather or owned: threads() gave one thread for direct)
  }

  ForceScheme scheme_ = ForceScheme::automatic;
  SerialScatter<Model> serial_;
  GatherTeam<Model> gather_;
  OwnedTeam<Model> owned_;
  SchemeTrial trial_;
  bool owned_step_ = false;
  bool one_thread_ = false;  // (the step threads() was asked for: automatic's one thread)
};

}  // namespace bdem
