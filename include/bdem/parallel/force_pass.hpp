#pragma once
// The force-pass executor a Simulation runs (settings.force_scheme): the
// one-thread scatter, the two-pass gather or the owned team, picked per
// step; with ForceScheme::automatic, one thread scatters and a team tries
// both team executors and keeps the faster (SchemeTrial). Every choice
// gives the same bits.
#include <bdem/parallel/threads.hpp>
#include <bdem/engine/phase_timer.hpp>
#include <bdem/engine/settings.hpp>
#include <bdem/parallel/executor.hpp>
#include <bdem/parallel/gather_team.hpp>
#include <bdem/parallel/owned_team.hpp>
#include <bdem/parallel/serial_scatter.hpp>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace bdem {

// The automatic scheme's choice of a team executor: both run
// (bit-identical results) in alternating rounds, and the one with the
// shorter median round is kept: which is faster depends on the sample and
// the machine (docs/PERFORMANCE.md, section 2). A round's first step is
// not timed (it renews what the other scheme left: the ghost copies, the
// cache). The trial runs over the first team steps and again every
// retrial_interval team steps: the first one sees the owned pass before
// its split is balanced, and a noisy machine can mislead one trial (a
// first trial has kept the slower gather: docs/PERFORMANCE.md).
class SchemeTrial {
public:
  static constexpr std::uint32_t round = 16, rounds = 6;
  static constexpr std::uint32_t retrial_interval = 16384;

  // The scheme chosen (automatic while a trial runs).
  ForceScheme chosen() const { return choice_; }

  // The scheme of the next team step.
  ForceScheme next() {
    if (choice_ != ForceScheme::automatic) {
      if (++steps_since_choice_ < retrial_interval) return choice_;
      choice_ = ForceScheme::automatic;
      steps_since_choice_ = 0;
      trial_step_ = 0;
      for (auto& seconds : seconds_) seconds.clear();
    }
    const auto now = std::chrono::steady_clock::now();
    const std::uint32_t k = trial_step_++;
    if (k > 0 && k % round == 0) {
      const std::uint32_t r = k / round - 1;
      seconds_[r % 2].push_back(std::chrono::duration<double>(now - round_start_).count());
      if (r + 1 == rounds) {
        auto median = [](std::vector<double> v) {
          std::sort(v.begin(), v.end());
          return v[v.size() / 2];
        };
        choice_ = median(seconds_[1]) < median(seconds_[0]) ? ForceScheme::owned : ForceScheme::gather;
        return choice_;
      }
    }
    if (k % round == 1) round_start_ = now;
    return (k / round) % 2 ? ForceScheme::owned : ForceScheme::gather;
  }

private:
  ForceScheme choice_ = ForceScheme::automatic;  // automatic: not chosen yet
  std::uint32_t trial_step_ = 0, steps_since_choice_ = 0;
  std::vector<double> seconds_[2];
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

  // The threads of a step when `available` are at hand and the step has
  // `interactions` bonds and contacts (1: the one-thread scatter, or too
  // few to share).
  int threads(int available, std::size_t interactions) const {
    if (scheme_ == ForceScheme::direct) return 1;
    return team_size_of(available, interactions, parallel_min_interactions);
  }

  // One step on f.threads threads.
  StepReport<S> step(ForcePassParts<Model>& f, PhaseClock& clock) {
    if (f.threads <= 1)
      return scheme_ == ForceScheme::gather ? gather_.step(f, clock) : serial_.step(f, clock);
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
    return owned_step_ ? owned_.finish(s, clock) : gather_.finish(s, clock);
  }

  // The team scheme automatic chose (gather or owned; automatic while a
  // trial runs).
  ForceScheme team_scheme_chosen() const { return trial_.chosen(); }
  OwnedTeam<Model>& owned() { return owned_; }
  const OwnedTeam<Model>& owned() const { return owned_; }

private:
  ForceScheme team_scheme() {
    if (scheme_ == ForceScheme::owned) return ForceScheme::owned;
    if (scheme_ != ForceScheme::automatic) return ForceScheme::gather;
    return trial_.next();
  }

  ForceScheme scheme_ = ForceScheme::automatic;
  SerialScatter<Model> serial_;
  GatherTeam<Model> gather_;
  OwnedTeam<Model> owned_;
  SchemeTrial trial_;
  bool owned_step_ = false;
};

}  // namespace bdem
