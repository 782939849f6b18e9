// How many cycles the FP16 conversions of the half sweep cost here, against a vaddps (issue 16).
//
// The half sweep is compute-bound (docs/PERFORMANCE.md); this times the instructions it is made
// of, each in eight independent streams so that throughput, not latency, is measured: vaddps and
// vfmadd on zmm (the collision), vcvtph2ps from memory (a population loaded) and vcvtps2ph to
// memory (one stored), and a plain zmm store for comparison. Not part of the build (it needs
// AVX-512 and F16C):
//   g++ -O2 -march=native bench/conversion_rate.cpp -o /tmp/conversion_rate && /tmp/conversion_rate
#include <immintrin.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>

namespace {

// 16 kB each: in L1, so the stores time the store path and not a write-back to L2.
alignas(64) std::uint16_t codes[8 * 1024];
alignas(64) float floats[4 * 1024];

// The best of five timed runs, after one untimed (the clock ramps up, the lines come in).
template <class F>
double ns_per_instruction(F body, long n) {
  body(n / 4);
  double best = 1e30;
  for (int k = 0; k < 5; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    body(n);
    best = std::min(
        best,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n * 1e9);
  }
  return best;
}

// Eight vectors, kept in registers and opaque to the optimiser.
#define SETTLER_OPAQUE8(a0, a1, a2, a3, a4, a5, a6, a7) \
  asm volatile("" : "+v"(a0), "+v"(a1), "+v"(a2), "+v"(a3), "+v"(a4), "+v"(a5), "+v"(a6), "+v"(a7))
#define SETTLER_EACH8(op) op(0) op(1) op(2) op(3) op(4) op(5) op(6) op(7)

}  // namespace

int main() {
  const long n = 100'000'000;
#define DECLARE(k) __m512 a##k = _mm512_set1_ps(1);
#define OPAQUE SETTLER_OPAQUE8(a0, a1, a2, a3, a4, a5, a6, a7)
  const double add = ns_per_instruction(
      [](long m) {
        SETTLER_EACH8(DECLARE)
        const __m512 b = _mm512_set1_ps(1e-9f);
        for (long i = 0; i < m; i += 8) {
#define ADD(k) a##k = _mm512_add_ps(a##k, b);
          SETTLER_EACH8(ADD)
          OPAQUE;
        }
      },
      n);
  const double fma = ns_per_instruction(
      [](long m) {
        SETTLER_EACH8(DECLARE)
        const __m512 b = _mm512_set1_ps(1e-9f);
        for (long i = 0; i < m; i += 8) {
#define FMA(k) a##k = _mm512_fmadd_ps(a##k, b, b);
          SETTLER_EACH8(FMA)
          OPAQUE;
        }
      },
      n);
  const double load = ns_per_instruction(
      [](long m) {
        SETTLER_EACH8(DECLARE)
        for (long i = 0; i < m; i += 8) {
          const std::uint16_t* p = codes + (i * 16 & 0x1FFF);
#define LOAD(k) \
  a##k = _mm512_cvtph_ps(_mm256_load_si256(reinterpret_cast<const __m256i*>(p + 16 * k)));
          SETTLER_EACH8(LOAD)
          OPAQUE;
        }
      },
      n);
  const double store = ns_per_instruction(
      [](long m) {
        SETTLER_EACH8(DECLARE)
        for (long i = 0; i < m; i += 8) {
          std::uint16_t* p = codes + (i * 16 & 0x1FFF);
          OPAQUE;
#define STORE(k) \
  _mm256_store_si256(reinterpret_cast<__m256i*>(p + 16 * k), _mm512_cvtps_ph(a##k, 8));
          SETTLER_EACH8(STORE)
        }
      },
      n);
  const double plain = ns_per_instruction(
      [](long m) {
        SETTLER_EACH8(DECLARE)
        for (long i = 0; i < m; i += 8) {
          float* p = floats + (i * 16 & 0xFFF);
          OPAQUE;
#define PLAIN(k) _mm512_store_ps(p + 16 * k, a##k);
          SETTLER_EACH8(PLAIN)
        }
      },
      n);
  // Assumed, not measured: two 512-bit FP add pipes (Zen 4/5), so a vaddps issues every half
  // cycle, which gives the clock (where perf counters exist, perf stat -e cycles checks it).
  const double cycle = 2 * add;
  std::printf(
      "ns per instruction (zmm, 16 floats): vaddps %.3f, vfmadd %.3f, vcvtph2ps from memory %.3f, "
      "vcvtps2ph to memory %.3f, vmovaps store %.3f\n",
      add, fma, load, store, plain);
  std::printf(
      "in cycles (a vaddps taken as 1/2 cycle: clock %.2f GHz): vfmadd %.2f, vcvtph2ps %.2f, "
      "vcvtps2ph %.2f, vmovaps store %.2f\n",
      1 / cycle, fma / cycle, load / cycle, store / cycle, plain / cycle);
}
