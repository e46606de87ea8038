#pragma once
// The bond pass (DESIGN.md, Shape): every bond's kinematics, law and
// forces over a block of bonds, in bond order. How the forces reach the
// particles is the executor's (parallel/): added to both particles
// (direct), written per bond for a later gather (arrays), or added only to
// the sides a thread owns (owned; ghost: a thread's copies of another's
// bonds, without outputs or books). Each block writes its own sums.
#include <bdem/parallel/bond_batch.hpp>
#include <bdem/core/bonds.hpp>
#include <bdem/core/error.hpp>
#include <bdem/parallel/pair_kinematics.hpp>
#include <bdem/parallel/threads.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/parallel/prefetch.hpp>
#include <bdem/engine/breakage.hpp>
#include <bdem/engine/force_rows.hpp>
#include <bdem/laws/concepts.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

namespace bdem {

// How a bond pass delivers forces (docs/PERFORMANCE.md, section 2):
//  direct: adds every bond's force and torques to its particles (one thread);
//  arrays: writes them to the per-bond rows (the two-pass gather);
//  owned:  evaluates the bonds (their history, outputs, power, breakage)
//          and adds the sides in [own0, own1);
//  ghost:  evaluates a thread's copies of other threads' bonds and adds
//          only the sides in [own0, own1): no outputs, no books.
enum class BondDelivery : std::uint8_t { direct, arrays, owned, ghost };

struct Ownership {
  Index own0 = 0, own1 = 0;
  bool owns(Index p) const { return p >= own0 && p < own1; }
};

// Where a pass delivers besides the stores.
template <class S>
struct BondPassTarget {
  ForceRows<S> rows{};         // arrays: the per-bond force and torques
  const Index* j = nullptr;    // owned: the j column it reads (renamed by the executor)
  Ownership owner{};           // owned, ghost: the particles whose sides it adds
  // owned, ghost: a particle index from halo_from on names row (index -
  // halo_from) of these columns (the executor's copies of particles that
  // other threads integrate), read instead of the store's.
  Index halo_from = ~Index(0);
  const Vec3<S>* halo_x = nullptr;
  const Vec3<S>* halo_v = nullptr;
  const Vec3<S>* halo_w = nullptr;
};

template <class BondLaw>
class BondPass {
public:
  using S = typename BondLaw::Scalar;
  using Params = typename BondLaw::Params;
  using Bonds = BondStore<S, typename BondLaw::State>;
  // (laws/concepts.hpp: a law's moments are added to the torques below)
  static constexpr bool moments = MomentBondLaw<BondLaw>;

  BondPass() = default;
  // The pair parameters (PhaseTable::bond_columns) and the lanes of the
  // vector kernel (SimulationSettings::vector_width: 0 the widest).
  BondPass(std::vector<Params> params, unsigned vector_width) : params_(std::move(params)) {
    if constexpr (std::is_same_v<S, double>) {
      kernels_ = bond_batch_kernels(vector_width);
      if (kernels_.kinematics) {
        lanes_table_ = Lanes::table(params_);
        lanes_ = Lanes::kernel(kernels_.width, lanes_table_);
      }
    } else
      require(vector_width <= 1, "vector_width", vector_width,
              "the vector bond kernel is for double precision; use 0 or 1");
  }

  const std::vector<Params>& params() const { return params_; }
  // Lanes of the bond kernel in use (1: scalar).
  unsigned vector_width() const { return kernels_.width; }

  // The sums of `blocks` bond blocks (their partial[0 .. 2) in partials()),
  // in block order: the power on the bonds. With dead rows in the store
  // (prepare()), the sums are those of blocks of reduction_block live
  // bonds, as the compacted store gives them: each block of rows sums the
  // live block that begins in it, and keeps the terms of its first live
  // rows that belong to the one begun before it (carry), added here in
  // row order.
  std::vector<S>& partials() { return partials_; }
  S* partial(std::size_t block) { return &partials_[2 * block]; }
  S power(std::size_t blocks) const {
    S work = 0;
    if (!masked_) {
      for (std::size_t k = 0; k < blocks; ++k) work += partials_[2 * k + 1];
      return work;
    }
    S open = 0;
    bool begun = false;
    for (std::size_t k = 0; k < blocks; ++k) {
      const std::size_t carry = carry_of(k), live = live_before_[k + 1] - live_before_[k];
      for (std::size_t q = 0; q < carry; ++q) open -= carry_[k * reduction_block + q];
      if (carry < live) {
        if (begun) work += open;
        open = partials_[2 * k + 1];
        begun = true;
      }
    }
    if (begun) work += open;
    return work;
  }
  // Before a step's pass over B (serial): its dead rows, counted per block
  // for power() when B has any.
  void prepare(const Bonds& B) {
    masked_ = B.dead_rows() != 0;
    if (!masked_ || (prepared_version_ == B.mask_version() && prepared_rows_ == B.size())) return;
    prepared_version_ = B.mask_version();
    prepared_rows_ = B.size();
    const std::size_t blocks = block_count(B.size());
    live_before_.resize(blocks + 1);
    std::size_t live = 0;
    for (std::size_t k = 0; k < blocks; ++k) {
      live_before_[k] = live;
      const auto first = B.dead.begin() + std::ptrdiff_t(k * reduction_block);
      const auto last = B.dead.begin() + std::ptrdiff_t(std::min(B.size(), (k + 1) * reduction_block));
      live += std::size_t(last - first) - std::size_t(std::count(first, last, std::uint8_t(1)));
    }
    live_before_[blocks] = live;
    carry_.resize(B.size());
  }

  // The elastic energy in the bonds at the last force evaluation: from
  // each bond's law state and the strain it saw (normal strain kept per
  // bond, shear strain u_s / L0), in fixed blocks (of live bonds: dead rows
  // are skipped, as if compacted out).
  S stored_energy(const Bonds& B) const {
    if (B.dead_rows() != 0) return stored_energy_masked(B);
    S stored = 0;
    for (std::size_t k = 0; k < block_count(B.size()); ++k) {
      S block = 0;
      for (std::size_t b = k * reduction_block; b < std::min(B.size(), (k + 1) * reduction_block); ++b) {
        const S l0 = B.length0[b];
        const BondStrain<S> e{B.strain_normal[b], B.shear_displacement[b] / l0};
        block += BondLaw::stored_energy_density(params_[B.pair[b]], B.state[b], e) * B.area[b] * l0;
      }
      stored += block;
    }
    return stored;
  }

  // Bonds b0 .. b1 (or list[b0 .. b1) when a list is given) of B over the
  // step dt: their law states and outputs, their forces as Pass delivers
  // them (to `to`), their breakages appended to `broken` in bond order,
  // and the block's sums in partial[0 .. 2) (0 and the power on the bonds).
  // The arithmetic of a bond is the same in every pass (and the same as in
  // the first engine).
  // Dead rows (BondStore::dead) give no force, change no state and add
  // nothing to the books; the per-bond rows of the arrays pass are zero
  // for them.
  template <BondDelivery Pass>
  BDEM_FLATTEN void block(ParticleStore<S>& P, Bonds& B, S dt, std::size_t b0, std::size_t b1,
                          S* partial, std::vector<PendingBreak<S>>& broken,
                          const BondPassTarget<S>& to = {}, const Index* list = nullptr) {
    const Vec3<S>* const x = P.position.data();
    const Vec3<S>* const v = P.velocity.data();
    const Vec3<S>* const w = P.spin.data();
    Vec3<S>* const force = P.force.data();
    Vec3<S>* const torque = P.torque.data();
    const Index* const bi = B.i.data();
    // (the owned pass reads another thread's j from its halo row: route_halo)
    const Index* const bj = Pass == BondDelivery::owned ? to.j : B.j.data();
    const PairIndex* const pair = B.pair.data();
    const S* const length0 = B.length0.data();
    const S* const area_of = B.area.data();
    const S* const branch = B.branch_i.data();
    Vec3<S>* const shear = B.shear_displacement.data();
    auto* const lane_state = lane_rows(B.state);  // (the hot part of a split state)
    S* const normal_force = B.normal_force.data();
    S* const damage = B.damage.data();
    const auto* const params_of = params_.data();
    Vec3<S>* const out_f = to.rows.force;
    Vec3<S>* const out_ti = to.rows.torque_i;
    Vec3<S>* const out_tj = to.rows.torque_j;
    const Ownership owner = to.owner;
    S work = 0;
    S* const strain_normal = B.strain_normal.data();
    auto bond_at = [list](std::size_t k) { return list ? std::size_t(list[k]) : k; };
    const std::uint8_t* const dead = B.dead_rows() != 0 ? B.dead.data() : nullptr;
    // (with dead rows: the powers of this block's first live rows, of the
    // live block begun before it, go to carry_, power())
    std::size_t carry_left = 0;
    S* carry_out = nullptr;
    if (Pass != BondDelivery::ghost && masked_ && !list) {
      carry_left = carry_of(b0 / reduction_block);
      carry_out = carry_.data() + b0;
    }
    auto skip = [&](std::size_t b) {  // (a dead row)
      if constexpr (Pass == BondDelivery::arrays) {
        out_f[b] = Vec3<S>::Zero();
        out_tj[b] = Vec3<S>::Zero();
        out_ti[b] = Vec3<S>::Zero();
      } else {
        (void)b;
      }
    };
    // The particle i of the current run of bonds (sorted by i) keeps its
    // force and torque in registers while the run lasts: the same additions
    // in the same order, without a store-to-load chain through memory from
    // one bond to the next. (A bond of another i ends the run before it
    // adds anything, so no bond's j can be the particle held.)
    constexpr Index none = std::numeric_limits<Index>::max();
    Index run_i = none;
    Vec3<S> run_force, run_torque;
    auto flush_run = [&] {
      if (run_i == none) return;
      force[run_i] = run_force;
      torque[run_i] = run_torque;
      run_i = none;
    };
    // After the law: outputs (computed by the caller: the new shear
    // displacement, the power -F_j . (v_j - v_i) at the contact point, the
    // normal force), forces to the particles (or the per-bond arrays),
    // energy sums and the crack record (made by `breakage` when the bond
    // failed), bond by bond in order.
    auto finish = [&](std::size_t b, const Vec3<S>& shear_displacement, S power, S bond_normal_force,
                      S bond_damage, S bond_strain_normal, BondFailure failure,
                      const Vec3<S>& force_j, const Vec3<S>& torque_j, const Vec3<S>& torque_i,
                      auto&& breakage) {
      const Index i = bi[b], j = bj[b];
      shear[b] = shear_displacement;
      if constexpr (Pass == BondDelivery::arrays) {
        out_f[b] = force_j;
        out_tj[b] = torque_j;
        out_ti[b] = torque_i;
      } else {
        if (Pass == BondDelivery::direct || owner.owns(j)) {
          force[j] += force_j;
          torque[j] += torque_j;
        }
        if (Pass == BondDelivery::direct || owner.owns(i)) {
          if (i != run_i) {
            flush_run();
            run_i = i;
            run_force = force[i];
            run_torque = torque[i];
          }
          run_force -= force_j;
          run_torque -= torque_i;
        }
      }
      if constexpr (Pass == BondDelivery::ghost) return;  // (its owner keeps the outputs and books)
      if (carry_left != 0) [[unlikely]] {
        *carry_out++ = power;
        --carry_left;
      } else {
        work -= power;
      }
      normal_force[b] = bond_normal_force;
      damage[b] = bond_damage;
      strain_normal[b] = bond_strain_normal;
      if (failure != BondFailure::none) [[unlikely]]
        broken.push_back(breakage());
    };
    // (a halo pass reads the rows of other threads' particles from the halo)
    constexpr bool halo_pass = Pass == BondDelivery::owned || Pass == BondDelivery::ghost;
    auto row = [&](const Vec3<S>* store, const Vec3<S>* halo, Index p) -> const Vec3<S>& {
      if constexpr (halo_pass)
        if (p >= to.halo_from) return halo[p - to.halo_from];
      return store[p];
    };
    auto one = [&](std::size_t b) {
      if (dead && dead[b]) [[unlikely]] {
        skip(b);
        return;
      }
      const Index i = bi[b], j = bj[b];
      const Vec3<S>&xi = row(x, to.halo_x, i), &xj = row(x, to.halo_x, j);
      const Vec3<S>&wi = row(w, to.halo_w, i), &wj = row(w, to.halo_w, j);
      const PairFrame<S> f = pair_frame(xi, xj, row(v, to.halo_v, i), row(v, to.halo_v, j), wi, wj, branch[b]);
      Vec3<S> u = shear[b];
      advance_shear_displacement(u, f, wi, wj, dt);
      const S l0 = length0[b];
      BondStrain<S> e{(f.distance - l0) / l0, u / l0};
      if constexpr (moments) {
        const S area = area_of[b];
        const BondStressWithMoments<S> s = with_state(B.state, b, [&](auto& state) {
          return BondLaw::respond(params_of[pair[b]], state, e, rotation(f.normal, wi, wj, dt, area, l0));
        });
        const Vec3<S> force_j = -area * (s.normal * f.normal + s.shear);
        const Vec3<S> moment_j = moment_on_j(s, f.normal, area);
        finish(b, e.shear * l0, force_j.dot(f.relative_velocity) + moment_j.dot(wj - wi),
               s.normal * area, s.damage, e.normal, s.failure, force_j,
               f.arm_j.cross(force_j) + moment_j, f.arm_i.cross(force_j) + moment_j, [&] {
                 return PendingBreak<S>{b, s.failure, xi + f.arm_i, e.normal, e.shear.norm(), s.crack_face};
               });
      } else {
        const BondStress<S> s = with_state(
            B.state, b, [&](auto& state) { return BondLaw::respond(params_of[pair[b]], state, e); });
        const S area = area_of[b];
        const Vec3<S> force_j = -area * (s.normal * f.normal + s.shear);
        finish(b, e.shear * l0, force_j.dot(f.relative_velocity), s.normal * area, s.damage, e.normal,
               s.failure, force_j, f.arm_j.cross(force_j), f.arm_i.cross(force_j), [&] {
                 return PendingBreak<S>{b, s.failure, xi + f.arm_i, e.normal, e.shear.norm(), s.crack_face};
               });
      }
    };
    std::size_t k = b0;
    if constexpr (std::is_same_v<S, double>) {
      if (kernels_.kinematics) {
        // In batches of 16 bonds: the kinematics and strains in vector lanes
        // (parallel/bond_batch.hpp), the laws (their vector path where they have
        // one, BondLawLanes, and bond by bond for the rest), the forces and
        // torques in lanes, then outputs and forces to the particles in bond
        // order. The same operations per bond as one(): bit-identical.
        const BondBatchInput in{bi,     bj,   x,         v,         w,         branch,
                                length0, shear, dt, list, to.halo_from, to.halo_x, to.halo_v, to.halo_w};
        // (a batch that reads no halo row runs the plain kernel: in the
        // owned pass most bonds of a block that crosses to another thread
        // do not; an owned bond's i is always the store's)
        auto reads_halo = [&](std::size_t k0, std::size_t m) {
          if (!halo_pass || !to.halo_x) return false;
          bool halo = false;
          for (std::size_t q = 0; q < m; ++q) {
            const std::size_t c = bond_at(k0 + q);
            halo |= bj[c] >= to.halo_from;
            if constexpr (Pass == BondDelivery::ghost) halo |= bi[c] >= to.halo_from;
          }
          return halo;
        };
        BondBatch t;
        BondFailure failure[BondBatch::size];
        bool crack_face[BondBatch::size];
        // (a law with moments: each slot's moment on j and its power)
        struct NoMoments {};
        struct Moments {
          Vec3<S> on_j[BondBatch::size];
          S power[BondBatch::size];
        };
        std::conditional_t<moments, Moments, NoMoments> moment;
        const bool prefetch_partners = P.size() >= partner_prefetch_min_particles;
        auto column = [&](const double (&a)[3][BondBatch::size], std::size_t q) {
          return Vec3<S>(a[0][q], a[1][q], a[2][q]);
        };
        while (k < b1) {
          const std::size_t n = std::min(BondBatch::size, b1 - k);
          if (!list) {
            prefetch_bond_rows(B, k + bond_prefetch_distance, Pass, to.rows);
            if (prefetch_partners) prefetch_bond_partners(P, B, bj, k + BondBatch::size, Pass, to);
          }
          (!reads_halo(k, n)                 ? kernels_.kinematics
           : Pass == BondDelivery::ghost ? kernels_.kinematics_halo
                                         : kernels_.kinematics_halo_j)(in, k, n, t);
          // (the slots of dead rows: no law, no state change, no output)
          unsigned dead_slots = 0;
          if (dead) [[unlikely]]
            for (std::size_t q = 0; q < n; ++q) dead_slots |= unsigned(dead[bond_at(k + q)] != 0) << q;
          const unsigned by_law =
              !lanes_           ? (1u << n) - 1
              : dead_slots == 0 ? lanes_(lanes_table_, pair, lane_state, list, k, n, t)
                                : lanes_keeping(dead_slots, pair, lane_state, list, k, n, t);
          for (std::size_t q = 0; q < n; ++q) {
            failure[q] = BondFailure::none;
            if (!(by_law & (1u << q))) continue;
            if (dead_slots & (1u << q)) [[unlikely]] {
              t.stress_normal[q] = t.damage[q] = 0;
              for (int d = 0; d < 3; ++d) t.stress_shear[d][q] = 0;
              continue;
            }
            const std::size_t c = bond_at(k + q);
            BondStrain<S> e{t.strain_normal[q], column(t.strain_shear, q)};
            if constexpr (moments) {
              // The statements below, and the slot's moment and its power.
              // (Apart: one lambda with both paths changed the code GCC
              // made for the laws without moments.)
              const Vec3<S> &wi = row(w, to.halo_w, bi[c]), &wj = row(w, to.halo_w, bj[c]);
              const Vec3<S> normal = column(t.normal, q);
              const S area = area_of[c];
              const BondStressWithMoments<S> st = with_state(B.state, c, [&](auto& state) {
                return BondLaw::respond(params_of[pair[c]], state, e,
                                        rotation(normal, wi, wj, dt, area, t.length0[q]));
              });
              moment.on_j[q] = moment_on_j(st, normal, area);
              moment.power[q] = moment.on_j[q].dot(wj - wi);
              t.stress_normal[q] = st.normal;
              t.damage[q] = st.damage;
              failure[q] = st.failure;
              crack_face[q] = st.crack_face;
              for (int d = 0; d < 3; ++d) {
                t.strain_shear[d][q] = e.shear[d];
                t.stress_shear[d][q] = st.shear[d];
              }
              continue;
            }
            const BondStress<S> st = with_state(B.state, c, [&](auto& state) {
              return BondLaw::respond(params_of[pair[c]], state, e);
            });
            t.stress_normal[q] = st.normal;
            t.damage[q] = st.damage;
            failure[q] = st.failure;
            crack_face[q] = st.crack_face;
            for (int d = 0; d < 3; ++d) {
              t.strain_shear[d][q] = e.shear[d];
              t.stress_shear[d][q] = st.shear[d];
            }
          }
          for (std::size_t q = 0; q < n; ++q) {
            t.area[q] = area_of[bond_at(k + q)];
            t.minus_area[q] = -t.area[q];
          }
          kernels_.forces(t, n);
          for (std::size_t q = 0; q < n; ++q) {
            const std::size_t c = bond_at(k + q);
            if (dead_slots & (1u << q)) [[unlikely]] {
              skip(c);
              continue;
            }
            if constexpr (moments) {
              finish(c, column(t.shear_displacement, q), t.power[q] + moment.power[q], t.normal_force[q],
                     t.damage[q], t.strain_normal[q], failure[q], column(t.force, q),
                     Vec3<S>(column(t.torque_j, q) + moment.on_j[q]),
                     Vec3<S>(column(t.torque_i, q) + moment.on_j[q]), [&] {
                       return PendingBreak<S>{c, failure[q], row(x, to.halo_x, bi[c]) + column(t.arm_i, q),
                                              t.strain_normal[q], column(t.strain_shear, q).norm(), crack_face[q]};
                     });
              continue;
            }
            finish(c, column(t.shear_displacement, q), t.power[q], t.normal_force[q], t.damage[q],
                   t.strain_normal[q], failure[q], column(t.force, q), column(t.torque_j, q),
                   column(t.torque_i, q), [&] {
                     return PendingBreak<S>{c, failure[q], row(x, to.halo_x, bi[c]) + column(t.arm_i, q), t.strain_normal[q],
                                     column(t.strain_shear, q).norm(), crack_face[q]};
                   });
          }
          k += n;
        }
      }
    }
    for (; k < b1; ++k) one(bond_at(k));
    flush_run();
    partial[0] = S(0);
    partial[1] = work;
  }

private:
  static_assert(BondLawLanesFor<BondLawLanes<BondLaw>, BondLaw>,
                "BondLawLanes<Law>: Table, Kernel, vector_path, table() and kernel() as in "
                "parallel/bond_batch.hpp; a law with moments has no vector path");

  // A law with moments (laws/concepts.hpp, BondRotation): the rotation of j
  // relative to i over the step as outer-fibre strains, R / L0 times its
  // parts perpendicular to n and along it; R = sqrt(A / pi).
  static BondRotation<S> rotation(const Vec3<S>& n, const Vec3<S>& wi, const Vec3<S>& wj, S dt,
                                  S area, S l0) {
    const S scale = std::sqrt(area / pi<S>) / l0;
    const Vec3<S> turned = (wj - wi) * dt;
    const S along = turned.dot(n);
    BondRotation<S> r;
    r.normal = n;
    r.turn = S(0.5) * (wi + wj).dot(n) * dt;
    r.bending = scale * (turned - along * n);
    r.twist = scale * along;
    return r;
  }
  // The moment on j from the outer-fibre stresses: -(I / R) bending -
  // (J / R) twist n, with I / R = A R / 4 and J / R = A R / 2.
  static Vec3<S> moment_on_j(const BondStressWithMoments<S>& s, const Vec3<S>& n, S area) {
    const S section_modulus = S(0.25) * area * std::sqrt(area / pi<S>);  // I / R
    return -section_modulus * (s.bending + S(2) * s.twist * n);
  }

  // From this many particles on, the bond pass prefetches its j particles
  // (prefetch_bond_partners). Below, their rows (120 bytes each in the five
  // columns the pass reads) stay in the cache, and the ten hints per bond
  // cost time (docs/PERFORMANCE.md, section 2.11: slower at 1e4 particles,
  // faster at 1e5).
  static constexpr std::size_t partner_prefetch_min_particles = 32768;

  // One batch of the store's rows, `first` on (this block's or the next
  // one's), into the cache: every column the bond pass reads, and for
  // writing those it writes (parallel/prefetch.hpp). Three batches ahead: the
  // best of the distances measured in docs/PERFORMANCE.md, section 2.9.
  static constexpr std::size_t bond_prefetch_distance = 3 * BondBatch::size;
  static void prefetch_bond_rows(const Bonds& B, std::size_t first, BondDelivery pass,
                                 const ForceRows<S>& rows) {
    constexpr std::size_t m = BondBatch::size;
    if (first + m > B.size()) return;  // (the store's last rows come without)
    prefetch_rows<m>(B.i.data() + first);
    prefetch_rows<m>(B.j.data() + first);
    prefetch_rows<m>(B.pair.data() + first);
    prefetch_rows<m>(B.length0.data() + first);
    prefetch_rows<m>(B.area.data() + first);
    prefetch_rows<m>(B.branch_i.data() + first);
    prefetch_rows<m, true>(B.shear_displacement.data() + first);
    prefetch_rows<m, true>(lane_rows(B.state) + first);  // (a split state's cold part: rarely read)
    if (pass == BondDelivery::ghost) return;  // (outputs stay with the owner)
    prefetch_rows<m, true>(B.normal_force.data() + first);
    prefetch_rows<m, true>(B.damage.data() + first);
    prefetch_rows<m, true>(B.strain_normal.data() + first);
    if (pass != BondDelivery::arrays) return;
    prefetch_rows<m, true>(rows.force + first);
    prefetch_rows<m, true>(rows.torque_i + first);
    prefetch_rows<m, true>(rows.torque_j + first);
  }

  // The particles j of the next batch (their i are this batch's, or the
  // next ones in order): positions, velocities and spins, and for writing
  // the force and torque the pass adds to. The j of a bond may lie
  // anywhere ahead of i along the space-filling curve (at 1e6 particles
  // one bond in eight reaches more than 4,096 particles ahead), out of the
  // hardware prefetcher's reach. One batch ahead: the bond rows are
  // already in the cache then (prefetch_bond_rows); 8 to 48 rows gave the
  // same (docs/PERFORMANCE.md, section 2.11).
  static void prefetch_bond_partners(const ParticleStore<S>& P, const Bonds& B, const Index* j_of,
                                     std::size_t first, BondDelivery pass, const BondPassTarget<S>& to) {
    constexpr std::size_t m = BondBatch::size;
    if (first + m > B.size()) return;
    const Index* const bj = j_of + first;
    for (std::size_t q = 0; q < m; ++q) {
      const Index j = bj[q];
      if (j >= to.halo_from) {  // (a halo row: no forces to write)
        const std::size_t r = j - to.halo_from;
        prefetch_row(to.halo_x + r);
        prefetch_row(to.halo_v + r);
        prefetch_row(to.halo_w + r);
        continue;
      }
      prefetch_row(P.position.data() + j);
      prefetch_row(P.velocity.data() + j);
      prefetch_row(P.spin.data() + j);
      if (pass == BondDelivery::arrays) continue;  // (forces: the bond's rows)
      prefetch_row<true>(P.force.data() + j);
      prefetch_row<true>(P.torque.data() + j);
    }
  }

  // The law's lanes over a batch with dead rows: they update every slot, so
  // the dead slots' states are put back after.
  template <class Row>
  [[gnu::noinline]] unsigned lanes_keeping(unsigned dead_slots, const PairIndex* pair, Row* state,
                                           const Index* list, std::size_t k, std::size_t n,
                                           BondBatch& t) const {
    Row kept[BondBatch::size];
    auto row_of = [&](std::size_t q) { return list ? std::size_t(list[k + q]) : k + q; };
    for (std::size_t q = 0; q < n; ++q)
      if (dead_slots & (1u << q)) kept[q] = state[row_of(q)];
    const unsigned by_law = lanes_(lanes_table_, pair, state, list, k, n, t);
    for (std::size_t q = 0; q < n; ++q)
      if (dead_slots & (1u << q)) state[row_of(q)] = kept[q];
    return by_law;
  }
  // The elastic energy with dead rows: blocks of reduction_block live bonds.
  S stored_energy_masked(const Bonds& B) const {
    S stored = 0, block = 0;
    std::size_t in_block = 0;
    for (std::size_t b = 0; b < B.size(); ++b) {
      if (B.is_dead(b)) continue;
      const S l0 = B.length0[b];
      const BondStrain<S> e{B.strain_normal[b], B.shear_displacement[b] / l0};
      block += BondLaw::stored_energy_density(params_[B.pair[b]], B.state[b], e) * B.area[b] * l0;
      if (++in_block == reduction_block) {
        stored += block;
        block = 0;
        in_block = 0;
      }
    }
    if (in_block != 0) stored += block;
    return stored;
  }
  // Of block k's live rows, how many belong to the live block begun before it.
  std::size_t carry_of(std::size_t k) const {
    const std::size_t begun = live_before_[k] % reduction_block;
    return begun == 0 ? 0 : std::min(reduction_block - begun, live_before_[k + 1] - live_before_[k]);
  }

  using Lanes = BondLawLanes<BondLaw>;
  std::vector<Params> params_;
  BondBatchKernels kernels_;
  typename Lanes::Table lanes_table_{};
  typename Lanes::Kernel lanes_ = nullptr;
  std::vector<S> partials_;
  // The dead rows of the store last prepared (prepare()).
  bool masked_ = false;
  std::uint64_t prepared_version_ = ~std::uint64_t(0);
  std::size_t prepared_rows_ = 0;
  std::vector<std::size_t> live_before_;  // per block (and one past): live rows before it
  std::vector<S> carry_;                  // per row (carry_of)
};

}  // namespace bdem
