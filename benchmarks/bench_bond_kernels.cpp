// Bond-kernel throughput: bond updates per second for each bond law, on
// 1e3 (in cache) to 1e7 (out of cache) bonds, 1 and 2 threads, including
// the gather of particle states (positions, velocities, spins, radii), the
// pair kinematics (normal, normal strain, objective shear increment), the
// law, and the scatter of forces and torques. A STREAM triad in the same
// binary gives the memory bandwidth; each kernel reports its fraction of
// the bandwidth bound (the rate at which its compulsory memory traffic
// would saturate the triad bandwidth).
//
//   bench_bond_kernels --benchmark_format=json   -> items_per_second per law/size/threads
//
// Names: <Law>/bonds:<N>/threads:<T>/scatter:<direct|buffers|twopass>.
//   direct   one thread, forces added straight into the particle arrays;
//   buffers  each thread owns a force/torque buffer over the particle window
//            its (contiguous, i-sorted) bond range touches; windows are summed
//            in thread order afterwards (deterministic);
//   twopass  pass 1 writes each bond's force and torques into bond arrays,
//            pass 2 gathers them per particle through an incidence list.
//
// The sample is synthetic: a simple cubic lattice (spacing = diameter) with
// 6 bonds per particle (+x, +y, +z and the xy, yz, zx face diagonals),
// particle order lexicographic, bonds sorted by i, positions jittered so
// that bonds sit between moderate compression and post-peak tension, small
// random velocities and spins, one bond sweep per iteration (positions are
// not integrated).
#include <benchmark/benchmark.h>

#include <bdem/laws/cpm_bond.hpp>
#include <bdem/laws/cyclic_damage_bond.hpp>
#include <bdem/laws/parallel_bond.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#ifndef BDEM_CXX_FLAGS
#define BDEM_CXX_FLAGS "unknown"
#endif

namespace {

using S = double;
using V = bdem::Vec3<S>;
using bdem::Index;

// ---------------------------------------------------------------- sample --

struct Sample {
  std::size_t n_particles = 0;
  std::vector<V> x, v, w, f, t;
  std::vector<S> r;
  std::vector<Index> bi, bj;
  std::vector<S> length0, area;
  std::vector<V> u_s;
  // Two-pass scheme: per-bond results and the incidence list (CSR).
  std::vector<V> bond_force, bond_torque_i, bond_torque_j;
  std::vector<Index> inc_offset, inc_bond;  // bond index * 2 + (0: as i, 1: as j)
  // Windowed per-thread buffers.
  std::vector<std::vector<V>> tf, tt;
  std::vector<Index> win_lo, win_hi;
  std::size_t bonds() const { return bi.size(); }
};

std::unique_ptr<Sample> make_sample(std::size_t target_bonds, S eps_lo, S eps_hi) {
  auto s = std::make_unique<Sample>();
  const std::size_t np = std::max<std::size_t>(8, target_bonds / 6);
  std::size_t side = std::size_t(std::ceil(std::cbrt(double(np))));
  const S a = 1e-3, rad = 0.5e-3;  // 1 mm lattice, touching spheres
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<S> u(-1, 1);
  auto id = [&](std::size_t ix, std::size_t iy, std::size_t iz) { return Index((iz * side + iy) * side + ix); };
  const std::size_t n = side * side * side;
  s->n_particles = n;
  s->x.resize(n);
  s->v.resize(n);
  s->w.resize(n);
  s->r.assign(n, rad);
  s->f.assign(n, V::Zero());
  s->t.assign(n, V::Zero());
  const int dirs[6][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {0, 1, 1}, {1, 0, 1}};
  // Lattice positions first (L0), then jitter: strains ~ jitter / L0.
  for (std::size_t iz = 0; iz < side; ++iz)
    for (std::size_t iy = 0; iy < side; ++iy)
      for (std::size_t ix = 0; ix < side; ++ix) {
        const Index p = id(ix, iy, iz);
        s->x[p] = V(S(ix) * a, S(iy) * a, S(iz) * a);
        s->v[p] = V(u(rng), u(rng), u(rng)) * 1e-3;   // m/s
        s->w[p] = V(u(rng), u(rng), u(rng)) * 1.0;    // rad/s
      }
  for (std::size_t iz = 0; iz < side && s->bonds() < target_bonds; ++iz)
    for (std::size_t iy = 0; iy < side && s->bonds() < target_bonds; ++iy)
      for (std::size_t ix = 0; ix < side && s->bonds() < target_bonds; ++ix)
        for (const auto& d : dirs) {
          const std::size_t jx = ix + d[0], jy = iy + d[1], jz = iz + d[2];
          if (jx >= side || jy >= side || jz >= side) continue;
          if (s->bonds() >= target_bonds) break;
          const Index i = id(ix, iy, iz), j = id(jx, jy, jz);
          s->bi.push_back(i);
          s->bj.push_back(j);
          s->length0.push_back((s->x[j] - s->x[i]).norm());
          s->area.push_back(bdem::pi<S> * rad * rad);
        }
  // Jitter: each particle moves by a random vector; the bond strain is then
  // roughly uniform in [eps_lo, eps_hi] after a global stretch.
  const S mid = 0.5 * (eps_lo + eps_hi), amp = 0.5 * (eps_hi - eps_lo);
  for (std::size_t p = 0; p < n; ++p) s->x[p] = s->x[p] * (1 + mid) + V(u(rng), u(rng), u(rng)) * (0.5 * amp * a);
  s->u_s.assign(s->bonds(), V::Zero());
  return s;
}

void prepare_twopass(Sample& s) {
  const std::size_t nb = s.bonds(), np = s.n_particles;
  s.bond_force.assign(nb, V::Zero());
  s.bond_torque_i.assign(nb, V::Zero());
  s.bond_torque_j.assign(nb, V::Zero());
  s.inc_offset.assign(np + 1, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    ++s.inc_offset[s.bi[b] + 1];
    ++s.inc_offset[s.bj[b] + 1];
  }
  for (std::size_t p = 0; p < np; ++p) s.inc_offset[p + 1] += s.inc_offset[p];
  s.inc_bond.assign(2 * nb, 0);
  std::vector<Index> fill(s.inc_offset.begin(), s.inc_offset.end() - 1);
  for (std::size_t b = 0; b < nb; ++b) {
    s.inc_bond[fill[s.bi[b]]++] = Index(2 * b);
    s.inc_bond[fill[s.bj[b]]++] = Index(2 * b + 1);
  }
}

void prepare_buffers(Sample& s, int threads) {
  s.tf.assign(threads, {});
  s.tt.assign(threads, {});
  s.win_lo.assign(threads, 0);
  s.win_hi.assign(threads, 0);
  const std::size_t nb = s.bonds();
  for (int t = 0; t < threads; ++t) {
    const std::size_t b0 = nb * t / threads, b1 = nb * (t + 1) / threads;
    Index lo = Index(s.n_particles), hi = 0;
    for (std::size_t b = b0; b < b1; ++b) {
      lo = std::min(lo, s.bi[b]);
      hi = std::max(hi, s.bj[b]);
    }
    if (b1 == b0) lo = hi = 0;
    s.win_lo[t] = lo;
    s.win_hi[t] = hi + 1;
    s.tf[t].assign(s.win_hi[t] - lo, V::Zero());
    s.tt[t].assign(s.win_hi[t] - lo, V::Zero());
  }
}

// ---------------------------------------------------------------- kernel --

constexpr S dt = 1e-7;

// Pair kinematics and the law for bond b; returns the force on j and the
// two lever arms. Objective shear update as MODEL.md 2.2 (and the engine):
// project u_s on the current tangent plane keeping its length, twist it
// with the mean spin about n (Rodrigues, small-angle series), add v_t dt.
#if defined(__GNUC__)
#define BDEM_BENCH_INLINE [[gnu::always_inline]] inline
#define BDEM_BENCH_FLATTEN [[gnu::flatten]]
#else
#define BDEM_BENCH_INLINE inline
#define BDEM_BENCH_FLATTEN
#endif

template <class Law>
BDEM_BENCH_INLINE void bond_kernel(const Sample& s, std::size_t b, const typename Law::Params& p,
                        typename Law::State& st, V& u_s, V& force_j, V& arm_i, V& arm_j) {
  const Index i = s.bi[b], j = s.bj[b];
  const V xi = s.x[i], xj = s.x[j];
  const V d = xj - xi;
  const S dist = d.norm();
  const V n = d * (S(1) / dist);
  const S ri = s.r[i], rj = s.r[j];
  const S fi = ri / (ri + rj);
  arm_i = fi * d;
  arm_j = (fi - S(1)) * d;
  const V vrel = (s.v[j] + s.w[j].cross(arm_j)) - (s.v[i] + s.w[i].cross(arm_i));
  V u = u_s;
  const S len2 = u.squaredNorm();
  if (len2 > S(0)) {
    // Drop the normal component and restore the length: the factor is
    // (1 - q)^(-1/2), q = (u.n)^2 / |u|^2, tiny when the normal turns little
    // in a step (series to q^2, error ~ q^3); exact sqrt otherwise.
    const S un = u.dot(n);
    V tng = u - un * n;
    const S q = un * un / len2;
    tng *= q < S(1e-5) ? S(1) + q * (S(0.5) + S(0.375) * q)
                       : (q < S(1) ? S(1) / std::sqrt(S(1) - q) : S(1));
    const S th = S(0.5) * (s.w[i] + s.w[j]).dot(n) * dt;
    const S th2 = th * th;
    const S c = S(1) - S(0.5) * th2, sn = th * (S(1) - th2 / S(6));
    u = c * tng + sn * n.cross(tng);
  }
  u += (vrel - vrel.dot(n) * n) * dt;
  const S l0 = s.length0[b];
  const S inv_l0 = S(1) / l0;
  bdem::BondStrain<S> e{(dist - l0) * inv_l0, u * inv_l0};
  const bdem::BondStress<S> out = Law::respond(p, st, e);
  u_s = e.shear * l0;
  force_j = -s.area[b] * (out.normal * n + out.shear);
}

template <class Law>
BDEM_BENCH_FLATTEN void sweep_direct(Sample& s, const typename Law::Params& p, std::vector<typename Law::State>& state) {
  std::fill(s.f.begin(), s.f.end(), V::Zero());
  std::fill(s.t.begin(), s.t.end(), V::Zero());
  const std::size_t nb = s.bonds();
  // Bonds are sorted by i: the i-side force and torque are summed in
  // registers while i stays the same and stored once per particle.
  Index cur = nb ? s.bi[0] : 0;
  V fi = V::Zero(), ti = V::Zero();
  for (std::size_t b = 0; b < nb; ++b) {
    V F, ai, aj;
    bond_kernel<Law>(s, b, p, state[b], s.u_s[b], F, ai, aj);
    const Index i = s.bi[b], j = s.bj[b];
    if (i != cur) {
      s.f[cur] += fi;
      s.t[cur] += ti;
      fi.setZero();
      ti.setZero();
      cur = i;
    }
    s.f[j] += F;
    s.t[j] += aj.cross(F);
    fi -= F;
    ti -= ai.cross(F);
  }
  if (nb) {
    s.f[cur] += fi;
    s.t[cur] += ti;
  }
}

template <class Law>
BDEM_BENCH_FLATTEN void sweep_buffers(Sample& s, const typename Law::Params& p, std::vector<typename Law::State>& state,
                   int threads) {
  const std::size_t nb = s.bonds();
#pragma omp parallel num_threads(threads)
  {
#ifdef _OPENMP
    const int t = omp_get_thread_num();
#else
    const int t = 0;
#endif
    auto& F = s.tf[t];
    auto& T = s.tt[t];
    std::fill(F.begin(), F.end(), V::Zero());
    std::fill(T.begin(), T.end(), V::Zero());
    const Index lo = s.win_lo[t];
    const std::size_t b0 = nb * t / threads, b1 = nb * (t + 1) / threads;
    for (std::size_t b = b0; b < b1; ++b) {
      V Fj, ai, aj;
      bond_kernel<Law>(s, b, p, state[b], s.u_s[b], Fj, ai, aj);
      const Index i = s.bi[b] - lo, j = s.bj[b] - lo;
      F[j] += Fj;
      F[i] -= Fj;
      T[j] += aj.cross(Fj);
      T[i] -= ai.cross(Fj);
    }
#pragma omp barrier
    // Reduce: each particle sums the windows that hold it, in thread order.
    const std::size_t np = s.n_particles;
    const std::size_t p0 = np * t / threads, p1 = np * (t + 1) / threads;
    for (std::size_t q = p0; q < p1; ++q) {
      V fq = V::Zero(), tq = V::Zero();
      for (int k = 0; k < threads; ++k)
        if (q >= s.win_lo[k] && q < s.win_hi[k]) {
          fq += s.tf[k][q - s.win_lo[k]];
          tq += s.tt[k][q - s.win_lo[k]];
        }
      s.f[q] = fq;
      s.t[q] = tq;
    }
  }
}

template <class Law>
BDEM_BENCH_FLATTEN void sweep_twopass(Sample& s, const typename Law::Params& p, std::vector<typename Law::State>& state,
                   int threads) {
  const std::ptrdiff_t nb = std::ptrdiff_t(s.bonds()), np = std::ptrdiff_t(s.n_particles);
#pragma omp parallel num_threads(threads)
  {
#pragma omp for schedule(static)
    for (std::ptrdiff_t b = 0; b < nb; ++b) {
      V Fj, ai, aj;
      bond_kernel<Law>(s, std::size_t(b), p, state[b], s.u_s[b], Fj, ai, aj);
      s.bond_force[b] = Fj;
      s.bond_torque_i[b] = -ai.cross(Fj);
      s.bond_torque_j[b] = aj.cross(Fj);
    }
#pragma omp for schedule(static)
    for (std::ptrdiff_t q = 0; q < np; ++q) {
      V fq = V::Zero(), tq = V::Zero();
      for (Index k = s.inc_offset[q]; k < s.inc_offset[q + 1]; ++k) {
        const Index e = s.inc_bond[k], b = e >> 1;
        if (e & 1) {
          fq += s.bond_force[b];
          tq += s.bond_torque_j[b];
        } else {
          fq -= s.bond_force[b];
          tq += s.bond_torque_i[b];
        }
      }
      s.f[q] = fq;
      s.t[q] = tq;
    }
  }
}

// ------------------------------------------------------------- bandwidth --

double g_triad_bw[3] = {0, 0, 0};  // bytes/s, by thread count (1, 2)

double triad(int threads, std::size_t n, int reps) {
  std::vector<double> a(n), b(n, 1.0), c(n, 2.0);
  const double q = 3.0;
  double best = 1e30;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::ptrdiff_t m = std::ptrdiff_t(n);
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::ptrdiff_t k = 0; k < m; ++k) a[k] = b[k] + q * c[k];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return 24.0 * double(n) / best;  // STREAM convention: 3 x 8 bytes per element
}

void BM_StreamTriad(benchmark::State& state) {
  const int threads = int(state.range(0));
  const std::size_t n = std::size_t(1) << 24;  // 3 x 128 MiB: out of cache
  std::vector<double> a(n), b(n, 1.0), c(n, 2.0);
  const double q = 3.0;
  const std::ptrdiff_t m = std::ptrdiff_t(n);
  for (auto _ : state) {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::ptrdiff_t k = 0; k < m; ++k) a[k] = b[k] + q * c[k];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(24 * n));
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(n));
  state.counters["threads"] = threads;
}

// ------------------------------------------------------------ law sweeps --

// Compulsory DRAM traffic per bond update: the bond's columns (i, j, L0, A
// read; u_s and the law state read and written) plus the particle columns
// shared by ~6 bonds each (x, v, w, r read; force, torque written).
template <class Law>
double bytes_per_bond(const Sample& s) {
  const double bond = 2 * sizeof(Index) + 2 * sizeof(S) + 2 * sizeof(V) + 2 * sizeof(typename Law::State);
  const double particle = 3 * sizeof(V) + sizeof(S) + 2 * sizeof(V);
  return bond + particle * double(s.n_particles) / double(s.bonds());
}

enum class Scatter { direct, buffers, twopass };

template <class Law>
typename Law::Params bench_params();
template <>
bdem::CyclicDamageBond<S>::Params bench_params<bdem::CyclicDamageBond<S>>() {
  bdem::CyclicDamageBond<S>::Params p;  // defaults; eps_t0 = 1.33e-4, eps_c0 = 1.33e-3
  p.softening = bdem::SofteningShape::exponential;
  p.break_tolerance = 0;  // keep every bond in the sweep
  return p;
}
template <>
bdem::ParallelBond<S>::Params bench_params<bdem::ParallelBond<S>>() {
  bdem::ParallelBond<S>::Params p;
  p.tensile_strength = 1e9;  // elastic everywhere: no bond leaves the sweep
  p.cohesion = 1e9;
  return p;
}
template <>
bdem::CpmBond<S>::Params bench_params<bdem::CpmBond<S>>() { return {}; }

template <class Law>
void BM_Bonds(benchmark::State& state, const char*, std::size_t nbonds, int threads, Scatter scheme) {
  // Strains between compression and post-peak tension (~ -5 eps_t0 .. 2 eps_t0).
  auto s = make_sample(nbonds, -6e-4, 2.5e-4);
  const auto params = bench_params<Law>();
  std::vector<typename Law::State> st(s->bonds());
  if (scheme == Scatter::twopass) prepare_twopass(*s);
  if (scheme == Scatter::buffers) prepare_buffers(*s, threads);
  auto sweep = [&] {
    switch (scheme) {
      case Scatter::direct: sweep_direct<Law>(*s, params, st); break;
      case Scatter::buffers: sweep_buffers<Law>(*s, params, st, threads); break;
      case Scatter::twopass: sweep_twopass<Law>(*s, params, st, threads); break;
    }
  };
  sweep();  // first touch: damage the pre-strained bonds once
  const std::clock_t c0 = std::clock();
  for (auto _ : state) {
    sweep();
    benchmark::DoNotOptimize(s->f.data());
    benchmark::ClobberMemory();
  }
  const double cpu_seconds = double(std::clock() - c0) / CLOCKS_PER_SEC;
  const double items = double(state.iterations()) * double(s->bonds());
  state.SetItemsProcessed(std::int64_t(items));
  // Per busy core: bond updates per second of process CPU time (all
  // threads); on a shared machine this is the per-core figure, while
  // items_per_second (wall clock) also counts time the threads waited.
  state.counters["items_per_cpu_second"] = items / std::max(cpu_seconds, 1e-9);
  const double bpb = bytes_per_bond<Law>(*s);
  state.counters["bonds"] = double(s->bonds());
  state.counters["threads"] = threads;
  state.counters["bytes_per_bond"] = bpb;
  state.counters["state_bytes"] = double(sizeof(typename Law::State));
  // Fraction of the bandwidth bound: achieved rate x compulsory bytes / triad bandwidth.
  state.counters["bw_fraction"] = benchmark::Counter(
      items * bpb / std::max(1.0, g_triad_bw[threads]), benchmark::Counter::kIsRate);
  state.counters["bw_bound_per_s"] = g_triad_bw[threads] / bpb;
  double damaged = 0;
  for (const auto& x : st) damaged += Law::damage(x) > 0 ? 1 : 0;
  state.counters["damaged_fraction"] = damaged / double(s->bonds());
}

template <class Law>
void register_law(const char* name) {
  for (std::size_t n : {std::size_t(1000), std::size_t(10000), std::size_t(100000), std::size_t(1000000),
                        std::size_t(10000000)}) {
    auto add = [&](int threads, Scatter scheme, const char* sname) {
      const std::string full = std::string(name) + "/bonds:" + std::to_string(n) + "/threads:" +
                               std::to_string(threads) + "/scatter:" + sname;
      auto* b = benchmark::RegisterBenchmark(full.c_str(), BM_Bonds<Law>, name, n, threads, scheme);
      b->Unit(benchmark::kMillisecond)->UseRealTime();
      if (n >= 1000000) b->Iterations(n >= 10000000 ? 3 : 20);
    };
    add(1, Scatter::direct, "direct");
#ifdef _OPENMP
    add(2, Scatter::buffers, "buffers");
    add(2, Scatter::twopass, "twopass");
#endif
  }
}

// The three scatter schemes give the same forces and torques (round-off).
double scatter_disagreement() {
  using Law = bdem::CyclicDamageBond<S>;
  const auto p = bench_params<Law>();
  auto a = make_sample(20000, -6e-4, 2.5e-4), b = make_sample(20000, -6e-4, 2.5e-4),
       c = make_sample(20000, -6e-4, 2.5e-4);
  std::vector<Law::State> sa(a->bonds()), sb(b->bonds()), sc(c->bonds());
  prepare_buffers(*b, 2);
  prepare_twopass(*c);
  for (int k = 0; k < 3; ++k) {
    sweep_direct<Law>(*a, p, sa);
    sweep_buffers<Law>(*b, p, sb, 2);
    sweep_twopass<Law>(*c, p, sc, 2);
  }
  double scale = 0, diff = 0;
  for (std::size_t q = 0; q < a->n_particles; ++q) {
    scale = std::max(scale, a->f[q].norm());
    diff = std::max({diff, (a->f[q] - b->f[q]).norm(), (a->f[q] - c->f[q]).norm()});
  }
  return diff / scale;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

}  // namespace

int main(int argc, char** argv) {
  std::printf("bench_bond_kernels: CPU %s; compiler flags: %s; OpenMP %s\n", cpu_model().c_str(),
              BDEM_CXX_FLAGS,
#ifdef _OPENMP
              "on"
#else
              "off"
#endif
  );
  benchmark::AddCustomContext("cpu_model", cpu_model());
  benchmark::AddCustomContext("cxx_flags", BDEM_CXX_FLAGS);
  // Triad bandwidth measured up front, so every kernel can report its fraction.
  g_triad_bw[1] = triad(1, std::size_t(1) << 24, 8);
#ifdef _OPENMP
  g_triad_bw[2] = triad(2, std::size_t(1) << 24, 8);
#else
  g_triad_bw[2] = g_triad_bw[1];
#endif
  std::printf("STREAM triad (best of 8, 3 x 128 MiB): 1 thread %.2f GB/s, 2 threads %.2f GB/s\n",
              g_triad_bw[1] * 1e-9, g_triad_bw[2] * 1e-9);
  benchmark::AddCustomContext("triad_GBps_1thread", std::to_string(g_triad_bw[1] * 1e-9));
  benchmark::AddCustomContext("triad_GBps_2threads", std::to_string(g_triad_bw[2] * 1e-9));
  std::printf("scatter schemes (direct, buffers, twopass) agree to %.2g of the largest force\n",
              scatter_disagreement());
  benchmark::RegisterBenchmark("StreamTriad/threads:1", BM_StreamTriad)->Arg(1)->UseRealTime();
#ifdef _OPENMP
  benchmark::RegisterBenchmark("StreamTriad/threads:2", BM_StreamTriad)->Arg(2)->UseRealTime();
#endif
  register_law<bdem::CyclicDamageBond<S>>("CyclicDamageBond");
  register_law<bdem::ParallelBond<S>>("ParallelBond");
  register_law<bdem::CpmBond<S>>("CpmBond");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
