// Forces and the contact law.
//
// Thread t owns the grains [i0, i1) (split_: a contiguous range of the cell-sorted arrays) and
// evaluates their pairs once (half list, Newton's third law). Every grain's force is summed in one
// order whatever the split: its weight, then the contributions of its pairs in list order (both
// halves: as i and as j), then the flat wall. One thread does exactly that by adding each pair's
// force at once. With several, a grain whose pairs all lie in its own thread's range (late_ == 0)
// is still summed at once, in the same order; a grain that another thread's pairs react on (few:
// those at the range boundaries) has every contribution, its own thread's too, written to the
// thread's buffer in list order, and after a barrier the owner adds them, buffers in thread order
// (= list order, since the ranges are). No atomics, and the bits do not depend on the split or the
// thread count: 1, 2 or 3 threads give the same trajectory (tested). So the split may follow the
// measured speed of the cores (System::balance), which a static split could not without changing
// the bits.
//
// The pairs in contact are gathered into batches (structure of arrays) and the contact law runs
// over a batch as one branch-free loop that the compiler vectorises; it is compiled for AVX-512,
// AVX2 and baseline x86-64 and picked at run time. No -ffast-math and no FP contraction
// (-ffp-contract=off, CMakeLists.txt) keep every lane's arithmetic exactly the scalar one: the same
// bits on every machine.
//
// Two stages per batch: the distance test of every listed pair writes only what it needs (pair,
// separation) into the next batch slot, which only a contact keeps; the velocities, spins and
// springs are gathered for the contacts alone. A pair that is not in contact forgets its spring
// (touch_ marks the ones that may hold one, so the others cost no store).
#include <omp.h>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "detail.hpp"
#include "stripes/dem/system.hpp"

namespace stripes::dem {

using detail::operator*;

namespace {

constexpr int kBatch = 64;
constexpr int kPad = 8;  // room for one vector of candidates past a nearly full batch

struct Batch {
  int n = 0;
  std::int32_t k[kBatch + kPad], i[kBatch + kPad], j[kBatch + kPad];
  double dx[kBatch + kPad], dy[kBatch + kPad], dz[kBatch + kPad], rsq[kBatch + kPad], meff[kBatch + kPad];
  double vx[kBatch + kPad], vy[kBatch + kPad], vz[kBatch + kPad];  // v_i - v_j, then the contact-point tangential velocity
  double wx[kBatch + kPad], wy[kBatch + kPad], wz[kBatch + kPad];  // w_i + w_j
  double sx[kBatch + kPad], sy[kBatch + kPad], sz[kBatch + kPad];  // tangential spring: in, then out
  double r[kBatch + kPad], rinv[kBatch + kPad], ccel[kBatch + kPad], fs2[kBatch + kPad], fsm[kBatch + kPad], fn[kBatch + kPad];
  double had[kBatch + kPad];  // 1: the spring was non-zero before projection
  double fx[kBatch + kPad], fy[kBatch + kPad], fz[kBatch + kPad], tx[kBatch + kPad], ty[kBatch + kPad], tz[kBatch + kPad], ov[kBatch + kPad];
};

struct Law {
  double kn, kt, mu, gn, gt, dt, R, c_over_kt;
};

// Square roots of a batch: SSE2 (baseline x86-64) two at a time. std::sqrt in a loop would keep
// the vectoriser off the whole loop (errno); the instruction is correctly rounded either way.
inline void sqrt_batch(double* out, const double* in, int n) {
#if defined(__SSE2__)
  int q = 0;
  for (; q + 2 <= n; q += 2) _mm_storeu_pd(out + q, _mm_sqrt_pd(_mm_loadu_pd(in + q)));
  for (; q < n; ++q) out[q] = std::sqrt(in[q]);
#else
  for (int q = 0; q < n; ++q) out[q] = std::sqrt(in[q]);
#endif
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define STRIPES_DEM_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define STRIPES_DEM_CLONES
#endif

// Part 1: normal force, tangential spring increment and projection, trial tangential force.
STRIPES_DEM_CLONES void law_part1(Batch& b, const Law& L) {
  const int n = b.n;
#pragma omp simd
  for (int q = 0; q < n; ++q) {
    const double dx = b.dx[q], dy = b.dy[q], dz = b.dz[q], meff = b.meff[q];
    const double r = b.r[q], rinv = 1.0 / r, rsqinv = rinv * rinv;
    const double vrx = b.vx[q], vry = b.vy[q], vrz = b.vz[q];
    const double vnn = vrx * dx + vry * dy + vrz * dz;
    const double vnx = dx * vnn * rsqinv, vny = dy * vnn * rsqinv, vnz = dz * vnn * rsqinv;
    // contact-point relative velocity: v_t + del x (R (w_i + w_j)) / r
    const double wrx = L.R * b.wx[q] * rinv, wry = L.R * b.wy[q] * rinv, wrz = L.R * b.wz[q] * rinv;
    const double vtx = vrx - vnx + (dy * wrz - dz * wry);
    const double vty = vry - vny + (dz * wrx - dx * wrz);
    const double vtz = vrz - vnz + (dx * wry - dy * wrx);
    // normal force per unit separation (spring + dashpot)
    const double ccel = L.kn * (1.0 - r) * rinv - meff * L.gn * vnn * rsqinv;
    // tangential spring: integrate, then project on the tangent plane
    double sx = b.sx[q] + vtx * L.dt, sy = b.sy[q] + vty * L.dt, sz = b.sz[q] + vtz * L.dt;
    b.had[q] = (sx != 0.0 || sy != 0.0 || sz != 0.0) ? 1.0 : 0.0;
    const double sdn = (sx * dx + sy * dy + sz * dz) * rsqinv;
    sx -= sdn * dx, sy -= sdn * dy, sz -= sdn * dz;
    const double cg = meff * L.gt;
    const double fsx = -(L.kt * sx + cg * vtx), fsy = -(L.kt * sy + cg * vty), fsz = -(L.kt * sz + cg * vtz);
    b.fs2[q] = fsx * fsx + fsy * fsy + fsz * fsz;
    b.fn[q] = L.mu * std::fabs(ccel * r);
    b.sx[q] = sx, b.sy[q] = sy, b.sz[q] = sz;
    b.vx[q] = vtx, b.vy[q] = vty, b.vz[q] = vtz;
    b.ccel[q] = ccel, b.rinv[q] = rinv;
  }
}

// Part 2: Coulomb's limit (slide, and cut the spring back to it), forces and torques.
STRIPES_DEM_CLONES void law_part2(Batch& b, const Law& L) {
  const int n = b.n;
#pragma omp simd
  for (int q = 0; q < n; ++q) {
    const double dx = b.dx[q], dy = b.dy[q], dz = b.dz[q], meff = b.meff[q], rinv = b.rinv[q];
    const double vtx = b.vx[q], vty = b.vy[q], vtz = b.vz[q];
    double sx = b.sx[q], sy = b.sy[q], sz = b.sz[q];
    const double cg = meff * L.gt;
    double fsx = -(L.kt * sx + cg * vtx), fsy = -(L.kt * sy + cg * vty), fsz = -(L.kt * sz + cg * vtz);
    const double fn = b.fn[q];
    const bool slide = b.fs2[q] > fn * fn;
    const double had = b.had[q];
    const double a = fn / b.fsm[q];  // used only when sliding, and then fsm > 0
    const double c = meff * L.c_over_kt;
    const double nsx = a * (sx + c * vtx) - c * vtx, nsy = a * (sy + c * vty) - c * vty,
                 nsz = a * (sz + c * vtz) - c * vtz;
    const double cut = slide ? had : 0.0;  // slide with a spring: cut it back to the limit
    sx = cut != 0.0 ? nsx : sx;
    sy = cut != 0.0 ? nsy : sy;
    sz = cut != 0.0 ? nsz : sz;
    const double scale = slide ? (had != 0.0 ? a : 0.0) : 1.0;
    fsx *= scale, fsy *= scale, fsz *= scale;
    b.sx[q] = sx, b.sy[q] = sy, b.sz[q] = sz;
    const double ccel = b.ccel[q];
    b.fx[q] = dx * ccel + fsx, b.fy[q] = dy * ccel + fsy, b.fz[q] = dz * ccel + fsz;
    // torque on i, and on j (equal radii): -R n x F_t
    b.tx[q] = -L.R * rinv * (dy * fsz - dz * fsy);
    b.ty[q] = -L.R * rinv * (dz * fsx - dx * fsz);
    b.tz[q] = -L.R * rinv * (dx * fsy - dy * fsx);
    b.ov[q] = 1.0 - b.r[q];
  }
}

void contact_law(Batch& b, const Law& L) {
  sqrt_batch(b.r, b.rsq, b.n);
  law_part1(b, L);
  sqrt_batch(b.fsm, b.fs2, b.n);
  law_part2(b, L);
}


// The distance test of the listed pairs of grains [i0, i1): each pair is written to the next batch
// slot, which only a contact (rsq < 1) keeps; `flush` empties the batch when fewer than kPad slots
// are left. A pair out of contact with a possibly non-zero spring (touch) has it cleared. Two
// versions, the same arithmetic in the same order (so the same bits): scalar, and AVX-512 over
// eight pairs at a time (gathers of the partners' positions, in-register compaction).
struct PairScan {
  const V3* X;
  const Pair* P;
  const std::int32_t* S;
  V3* SH;
  std::uint8_t* TO;
  V3* PF;  // non-null: zero the kept pair forces of every pair (set again for contacts)
  double lx, ly, hx, hy;
};

template <class Flush>
void scan_scalar(const PairScan& c, std::size_t i0, std::size_t i1, Batch& b, Flush&& flush) {
  for (std::size_t i = i0; i < i1; ++i) {
    const V3 xi = c.X[i];
    const std::int32_t ii = static_cast<std::int32_t>(i);
    for (std::int32_t k = c.S[i]; k < c.S[i + 1]; ++k) {
      const std::int32_t j = c.P[k].j;
      const V3 xj = c.X[j];
      double dx = xi.x - xj.x, dy = xi.y - xj.y;
      const double dz = xi.z - xj.z;
      if (dx > c.hx) dx -= c.lx;
      else if (dx < -c.hx) dx += c.lx;
      if (dy > c.hy) dy -= c.ly;
      else if (dy < -c.hy) dy += c.ly;
      const double rsq = dx * dx + dy * dy + dz * dz;
      const int q = b.n;
      b.k[q] = k, b.i[q] = ii, b.j[q] = j;
      b.dx[q] = dx, b.dy[q] = dy, b.dz[q] = dz, b.rsq[q] = rsq;
      const int contact = rsq < 1.0;
      // the contact has opened (rare): a predictable branch on both conditions at once
      if ((contact ^ 1) & c.TO[k]) c.SH[k] = {}, c.TO[k] = 0;
      if (c.PF) c.PF[k] = {};
      b.n += contact;
      if (b.n > kBatch - kPad) flush();
    }
  }
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define STRIPES_DEM_AVX512 1
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12's own _mm512_undefined_* in the headers
template <class Flush>
__attribute__((target("avx512f,avx512vl,avx512dq,avx512bw,popcnt"))) void scan_avx512(const PairScan& c, std::size_t i0,
                                                                                      std::size_t i1, Batch& b,
                                                                                      Flush&& flush) {
  const __m512d lx = _mm512_set1_pd(c.lx), ly = _mm512_set1_pd(c.ly), hx = _mm512_set1_pd(c.hx),
                hy = _mm512_set1_pd(c.hy), mhx = _mm512_set1_pd(-c.hx), mhy = _mm512_set1_pd(-c.hy),
                one = _mm512_set1_pd(1.0);
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), three = _mm256_set1_epi32(3);
  const double* base = &c.X[0].x;
  // eight consecutive pairs of the thread's range at a time, whatever their first grain
  const std::int32_t k0 = c.S[i0], k1 = c.S[i1];
  for (std::int32_t k = k0; k < k1; k += 8) {
    const int m = std::min(8, k1 - k);
    const __mmask8 live = static_cast<__mmask8>((1u << m) - 1);
    const __m512i pr = _mm512_maskz_loadu_epi64(live, c.P + k);  // Pair {i, j}: i low, j high
    const __m256i iv = _mm512_cvtepi64_epi32(pr), jv = _mm512_cvtepi64_epi32(_mm512_srli_epi64(pr, 32));
    const __m256i i3 = _mm256_mullo_epi32(iv, three), j3 = _mm256_mullo_epi32(jv, three);
    const __m512d z = _mm512_setzero_pd();
    const __m512d xi = _mm512_mask_i32gather_pd(z, live, i3, base, 8);
    const __m512d yi = _mm512_mask_i32gather_pd(z, live, i3, base + 1, 8);
    const __m512d zi = _mm512_mask_i32gather_pd(z, live, i3, base + 2, 8);
    const __m512d xj = _mm512_mask_i32gather_pd(z, live, j3, base, 8);
    const __m512d yj = _mm512_mask_i32gather_pd(z, live, j3, base + 1, 8);
    const __m512d zj = _mm512_mask_i32gather_pd(z, live, j3, base + 2, 8);
    __m512d dx = _mm512_sub_pd(xi, xj), dy = _mm512_sub_pd(yi, yj);
    const __m512d dz = _mm512_sub_pd(zi, zj);
    // minimum image, exactly the scalar if / else if
    const __mmask8 gx = _mm512_cmp_pd_mask(dx, hx, _CMP_GT_OQ);
    const __mmask8 lxm = _mm512_cmp_pd_mask(dx, mhx, _CMP_LT_OQ) & static_cast<__mmask8>(~gx);
    dx = _mm512_mask_sub_pd(dx, gx, dx, lx);
    dx = _mm512_mask_add_pd(dx, lxm, dx, lx);
    const __mmask8 gy = _mm512_cmp_pd_mask(dy, hy, _CMP_GT_OQ);
    const __mmask8 lym = _mm512_cmp_pd_mask(dy, mhy, _CMP_LT_OQ) & static_cast<__mmask8>(~gy);
    dy = _mm512_mask_sub_pd(dy, gy, dy, ly);
    dy = _mm512_mask_add_pd(dy, lym, dy, ly);
    const __m512d rsq = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    const __mmask8 contact = _mm512_cmp_pd_mask(rsq, one, _CMP_LT_OQ) & live;
    // springs of contacts that opened (rare)
    const __m128i touch = _mm_maskz_loadu_epi8(live, c.TO + k);
    const __mmask8 opened = static_cast<__mmask8>(_mm_test_epi8_mask(touch, touch) & ~contact & live);
    if (opened)
      for (int l = 0; l < m; ++l)
        if (opened >> l & 1) c.SH[k + l] = {}, c.TO[k + l] = 0;
    if (c.PF)
      for (int l = 0; l < m; ++l) c.PF[k + l] = {};
    // compaction in registers (a compress to memory is slow on some cores), full-width stores
    const int q = b.n;
    const __m256i kv = _mm256_add_epi32(_mm256_set1_epi32(k), lane);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.k + q), _mm256_maskz_compress_epi32(contact, kv));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.i + q), _mm256_maskz_compress_epi32(contact, iv));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.j + q), _mm256_maskz_compress_epi32(contact, jv));
    _mm512_storeu_pd(b.dx + q, _mm512_maskz_compress_pd(contact, dx));
    _mm512_storeu_pd(b.dy + q, _mm512_maskz_compress_pd(contact, dy));
    _mm512_storeu_pd(b.dz + q, _mm512_maskz_compress_pd(contact, dz));
    _mm512_storeu_pd(b.rsq + q, _mm512_maskz_compress_pd(contact, rsq));
    b.n += _mm_popcnt_u32(contact);
    if (b.n > kBatch - kPad) flush();
  }
}
#pragma GCC diagnostic pop

bool have_avx512() {
  static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                          __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
                          !std::getenv("STRIPES_DEM_NO_AVX512");
  return yes;
}
#endif

}  // namespace

void System::forces(bool kick, bool drift_after) {
  // Without a kick these are the forces of the present state (setup): the springs are not advanced
  // (no ds = v_t dt, nothing stored), as LAMMPS's setup does; advancing them here would count the
  // first step's increment twice for every contact present at the start.
  const bool advance = kick;
  Law law{d_.kn, d_.kt, d_.mu, d_.gamma_n, d_.gamma_t, advance ? d_.dt : 0.0, kRadius,
          d_.kt > 0 ? d_.gamma_t / d_.kt : 0.0};
  const double kn = d_.kn, mu = d_.mu, gn = d_.gamma_n;
  const double lx = box_.lx, ly = box_.ly, hx = 0.5 * lx, hy = 0.5 * ly;
  const double m = kMass, mpp = 0.5 * kMass, R = kRadius;
  const V3 mg = m * grav_;
  const bool wall = wall_, keep = keep_pair_forces_;
  const double wz = wall_z_ + R;
  const V3* X = x_.data();
  const V3* V = v_.data();
  const V3* W = w_.data();
  const std::uint8_t* FR = frozen_.data();
  const Pair* P = pairs_.data();
  const std::int32_t* S = start_.data();
  const std::int32_t* LO = react_lo_.data();
  const std::int32_t* HI = react_hi_.data();
  if (keep) pf_.resize(pairs_.size());
  V3* SH = shear_.data();
  std::uint8_t* TO = touch_.data();
  V3* PF = pf_.data();
  V3* F = f_.data();
  V3* T = t_.data();
  const int nt = threads();
  if (static_cast<int>(remote_.size()) < nt) remote_.resize(nt);
  if (split_.size() != static_cast<std::size_t>(nt) + 1) set_split(nt);  // thread count changed
  late_.resize(x_.size());
  std::uint8_t* LT = late_.data();
  busy_.resize(nt);
  double* BUSY = busy_.data();
  const std::size_t* SPL = split_.data();
  double maxov = 0;
  const double ts = static_cast<double>(step_ + 1 - build_step_) * d_.dt;  // for the next drift
  double maxd = 0, maxs = 0;
#pragma omp parallel num_threads(nt) reduction(max : maxov, maxd, maxs)
  {
    const int t = omp_get_thread_num(), tn = omp_get_num_threads();
    const double t_begin = tn > 1 ? omp_get_wtime() : 0.0;
    const std::size_t i0 = SPL[t], i1 = SPL[t + 1];
    const std::int32_t a0 = static_cast<std::int32_t>(i0), a1 = static_cast<std::int32_t>(i1);
    std::vector<Remote>& out = remote_[t];
    out.clear();
    Batch b;
    auto flush = [&] {
      for (int q = 0; q < b.n; ++q) {  // gather what the contact law needs, for contacts only
        const std::int32_t i = b.i[q], j = b.j[q];
        const V3 vi = V[i], vj = V[j], wi = W[i], wj = W[j], sh = SH[b.k[q]];
        b.meff[q] = (FR[i] | FR[j]) ? m : mpp;
        b.vx[q] = vi.x - vj.x, b.vy[q] = vi.y - vj.y, b.vz[q] = vi.z - vj.z;
        b.wx[q] = wi.x + wj.x, b.wy[q] = wi.y + wj.y, b.wz[q] = wi.z + wj.z;
        b.sx[q] = sh.x, b.sy[q] = sh.y, b.sz[q] = sh.z;
      }
      contact_law(b, law);
      for (int q = 0; q < b.n; ++q) {
        const std::int32_t k = b.k[q], i = b.i[q], j = b.j[q];
        if (advance) SH[k] = {b.sx[q], b.sy[q], b.sz[q]}, TO[k] = 1;
        const V3 fp{b.fx[q], b.fy[q], b.fz[q]}, tp{b.tx[q], b.ty[q], b.tz[q]};
        if (keep) PF[k] = fp;
        maxov = std::max(maxov, b.ov[q]);
        if (!LT[i]) {
          F[i].x += fp.x, F[i].y += fp.y, F[i].z += fp.z;
          T[i].x += tp.x, T[i].y += tp.y, T[i].z += tp.z;
        } else {
          out.push_back({i, fp, tp});
        }
        if (j >= a0 && j < a1 && !LT[j]) {  // in this thread's range, and summed at once
          F[j].x -= fp.x, F[j].y -= fp.y, F[j].z -= fp.z;
          T[j].x += tp.x, T[j].y += tp.y, T[j].z += tp.z;
        } else {  // F - f is F + (-f), bit for bit
          out.push_back({j, {-fp.x, -fp.y, -fp.z}, tp});
        }
      }
      b.n = 0;
    };
    // a grain is late when a pair of another range reacts on it (react_lo_/hi_: the lowest and
    // highest first grain of the pairs listing it second)
    for (std::size_t i = i0; i < i1; ++i) {
      F[i] = FR[i] ? V3{} : mg, T[i] = {};
      LT[i] = tn > 1 && (LO[i] < a0 || HI[i] >= a1);
    }
    const PairScan scan{X, P, S, SH, TO, keep ? PF : nullptr, lx, ly, hx, hy};
#ifdef STRIPES_DEM_AVX512
    if (have_avx512()) scan_avx512(scan, i0, i1, b, flush);
    else scan_scalar(scan, i0, i1, b, flush);
#else
    scan_scalar(scan, i0, i1, b, flush);
#endif
    if (b.n) flush();
    // flat plane, infinitely massive; viscous friction capped by Coulomb
    auto on_wall = [&](std::size_t i) {
      const V3 xi = X[i], vi = V[i], wi = W[i];
      if (FR[i] || xi.z >= wz) return;
      const double del = wz - xi.z;
      const double fnz = kn * del - m * gn * vi.z;
      const double vcx = vi.x - R * wi.y, vcy = vi.y + R * wi.x;  // velocity of the contact point
      double ftx = -m * gn * vcx, fty = -m * gn * vcy;
      const double ft2 = ftx * ftx + fty * fty, lim = mu * std::fabs(fnz);
      if (ft2 > lim * lim) {
        const double a = lim / std::sqrt(ft2);
        ftx *= a, fty *= a;
      }
      F[i].x += ftx, F[i].y += fty, F[i].z += fnz;
      T[i].x += R * fty, T[i].y -= R * ftx;
      maxov = std::max(maxov, del);
    };
    if (wall)
      for (std::size_t i = i0; i < i1; ++i)
        if (!LT[i]) on_wall(i);
    // The grains that receive no reaction from another thread are complete: their kick and drift
    // need not wait for the barrier (the same arithmetic as after it).
    if (kick) {
      const Displacement d = kick_drift(i0, i1, ts, true, drift_after, tn > 1 ? 1 : 0);
      maxd = d.d2, maxs = d.s2;
    }
    if (tn > 1) {
      const double t_wait = omp_get_wtime();
#pragma omp barrier
      const double t_resume = omp_get_wtime();
      for (int u = 0; u < tn; ++u)  // thread order is list order
        for (const Remote& r : remote_[u])
          if (r.j >= a0 && r.j < a1) {
            F[r.j].x += r.f.x, F[r.j].y += r.f.y, F[r.j].z += r.f.z;
            T[r.j].x += r.t.x, T[r.j].y += r.t.y, T[r.j].z += r.t.z;
          }
      if (wall)
        for (std::size_t i = i0; i < i1; ++i)
          if (LT[i]) on_wall(i);
      if (kick) {
        const Displacement d = kick_drift(i0, i1, ts, true, drift_after, 2);
        maxd = std::max(maxd, d.d2), maxs = std::max(maxs, d.s2);
      }
      BUSY[t] = (t_wait - t_begin) + (omp_get_wtime() - t_resume);
    }
  }
  max_overlap_ = maxov;
  if (drift_after) disp_ = {maxd, maxs};
  if (nt > 1) balance(nt);
}

}  // namespace stripes::dem
