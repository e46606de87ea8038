// The automatic force scheme's trial (parallel/force_pass.hpp, SchemeTrial),
// on made-up step times: its choice from the median rounds (a team slower
// than one thread, or faster by less than team_margin: one thread; faster
// by more: the faster team), its rounds in turn (gather, owned, one thread),
// the untimed first step of each round, the choice known once the trial's
// last step has run, and the trial again every retrial_interval steps.
// That the executors give the same bits: tests/test_parallel_engine.cpp.
#include "check.hpp"

#include <bdem/parallel/force_pass.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>

using namespace bdem;

namespace {

using Clock = std::chrono::steady_clock;

void choice_from_medians() {
  const double m = SchemeTrial::team_margin;
  CHECK(m > 0 && m < 0.2);
  // One thread faster, or as fast: one thread.
  CHECK(SchemeTrial::choose(2.0, 3.0, 1.0) == ForceScheme::direct);
  CHECK(SchemeTrial::choose(1.0, 1.0, 1.0) == ForceScheme::direct);
  // A team faster by less than the margin: one thread (no waits).
  CHECK(SchemeTrial::choose(1.0 - m / 2, 2.0, 1.0) == ForceScheme::direct);
  CHECK(SchemeTrial::choose(2.0, 1.0 - m / 2, 1.0) == ForceScheme::direct);
  // By more: the faster team; a tie between the teams keeps the gather.
  CHECK(SchemeTrial::choose(1.0 - 2 * m, 2.0, 1.0) == ForceScheme::gather);
  CHECK(SchemeTrial::choose(2.0, 1.0 - 2 * m, 1.0) == ForceScheme::owned);
  CHECK(SchemeTrial::choose(0.5, 0.6, 1.0) == ForceScheme::gather);
  CHECK(SchemeTrial::choose(0.6, 0.5, 1.0) == ForceScheme::owned);
  CHECK(SchemeTrial::choose(0.5, 0.5, 1.0) == ForceScheme::gather);
}

// Runs `steps` steps of the trial; a step on scheme s takes seconds(s, k)
// (k: the step's place in its round). Counts the steps per scheme.
struct Run {
  std::uint64_t gather = 0, owned = 0, one_thread = 0, other = 0;
};
Run drive(SchemeTrial& trial, Clock::time_point& now, std::uint64_t steps,
          const std::function<double(ForceScheme, std::uint64_t)>& seconds, std::uint64_t& step) {
  Run run;
  for (std::uint64_t n = 0; n < steps; ++n, ++step) {
    const ForceScheme s = trial.next();
    (s == ForceScheme::gather ? run.gather
     : s == ForceScheme::owned ? run.owned
     : s == ForceScheme::direct ? run.one_thread
                                : run.other)++;
    now += std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(seconds(s, step % SchemeTrial::round)));
    trial.stepped(now);
  }
  return run;
}

void trial_rounds_and_retrial() {
  const std::uint32_t round = SchemeTrial::round, rounds = SchemeTrial::rounds;
  const std::uint64_t trial_steps = std::uint64_t(round) * rounds;
  CHECK(rounds % 3 == 0 && rounds >= 6);  // (a median of at least two rounds each)
  SchemeTrial trial;
  Clock::time_point now{};
  std::uint64_t step = 0;
  CHECK(trial.chosen() == ForceScheme::automatic);
  // The rounds take turns: gather, owned, one thread.
  for (std::uint32_t r = 0; r < 3; ++r) {
    const ForceScheme expected[3] = {ForceScheme::gather, ForceScheme::owned, ForceScheme::direct};
    for (std::uint32_t k = 0; k < round; ++k) {
      CHECK(trial.next() == expected[r]);
      now += std::chrono::milliseconds(1);
      trial.stepped(now);
    }
  }
  step = 3 * round;
  // A busy machine: each team step 20 ms, one thread 1 ms; the first step
  // of a one-thread round (not timed) 1 s.
  auto busy = [](ForceScheme s, std::uint64_t k) {
    if (s == ForceScheme::direct) return k == 0 ? 1.0 : 1e-3;
    return 20e-3;
  };
  const Run first = drive(trial, now, trial_steps - 1 - 3 * round, busy, step);
  CHECK(trial.chosen() == ForceScheme::automatic);  // (one step of the trial left)
  drive(trial, now, 1, busy, step);
  CHECK(trial.chosen() == ForceScheme::direct);     // known after the trial's last step
  CHECK(first.other == 0);
  // The choice runs retrial_interval steps, then the trial again.
  const Run kept = drive(trial, now, SchemeTrial::retrial_interval - 1, busy, step);
  CHECK(kept.one_thread == SchemeTrial::retrial_interval - 1 && kept.gather + kept.owned == 0);
  CHECK(trial.chosen() == ForceScheme::direct);
  drive(trial, now, 1, busy, step);
  CHECK(trial.chosen() == ForceScheme::automatic);
  CHECK(trial.next() == ForceScheme::gather);
  // The machine is quiet again: the owned team 0.4 ms, the gather 0.5 ms,
  // one thread 1 ms; the first step of each owned round (not timed) 1 s.
  auto quiet = [](ForceScheme s, std::uint64_t k) {
    if (s == ForceScheme::owned) return k == 0 ? 1.0 : 0.4e-3;
    return s == ForceScheme::gather ? 0.5e-3 : 1e-3;
  };
  const Run second = drive(trial, now, trial_steps, quiet, step);
  CHECK(second.gather == trial_steps / 3 && second.owned == trial_steps / 3 &&
        second.one_thread == trial_steps / 3);
  CHECK(trial.chosen() == ForceScheme::owned);
  // A team that beats one thread by less than the margin: one thread.
  drive(trial, now, SchemeTrial::retrial_interval, quiet, step);
  CHECK(trial.chosen() == ForceScheme::automatic);
  const double close = 1e-3 * (1 - SchemeTrial::team_margin / 2);
  drive(trial, now, trial_steps,
        [&](ForceScheme s, std::uint64_t) { return s == ForceScheme::direct ? 1e-3 : close; }, step);
  CHECK(trial.chosen() == ForceScheme::direct);
  std::printf("trial of %llu steps (%u rounds of %u), again every %u steps, team margin %.2f\n",
              (unsigned long long)trial_steps, rounds, round, SchemeTrial::retrial_interval,
              SchemeTrial::team_margin);
}

}  // namespace

int main() {
  choice_from_medians();
  trial_rounds_and_retrial();
  return check::report("test_scheme_trial");
}
