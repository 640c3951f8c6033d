// Seeded noise for the simulator: every noise source (one axis of one sensor, one motor, one
// turbulence component) owns a NoiseStream seeded from the scenario seed and a stable source
// name, so changing or removing one source never shifts another's realisation.
//
// The whole chain is written out here rather than taken from <random>: the standard fixes the
// engines' output but not the distributions' algorithms (std::normal_distribution differs
// between libstdc++, libc++ and MSVC), and logs must be identical wherever they are made.
// The only library calls are std::exp, std::log and std::sqrt in the Gaussian draw's tables and
// rare branches: sqrt is exact by IEEE 754, and glibc, musl and the MSVC CRT round exp and log
// within an ulp. Builds sharing a libm therefore draw bit-identical noise, provided the compiler
// does not fuse a * b + c into FMAs (x86-64 without -mfma does not; elsewhere -ffp-contract=off).
#pragma once

#include <cmath>
#include <cstdint>
#include <string_view>

namespace gnc::sim {

// FNV-1a, 64 bit: a stable id for a source name ("imu.accel.x.white").
constexpr std::uint64_t source_id(std::string_view name) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : name) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

// splitmix64 (Steele, Lea, Flood 2014): the seeding generator the xoshiro authors recommend;
// it turns any 64-bit value, even 0, into well-mixed state words.
constexpr std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Layer edges x[i] and the ratios x[i + 1] / x[i] for 128 layers of equal area v under
// exp(-x^2 / 2); the base layer includes the tail beyond r (Marsaglia, Tsang 2000).
struct Ziggurat {
  static constexpr int layers = 128;
  static constexpr double r = 3.442619855899, v = 9.91256303526217e-3;
  double x[layers + 1], ratio[layers];
  Ziggurat() {
    double f = std::exp(-0.5 * r * r);
    x[0] = v / f;
    x[1] = r;
    x[layers] = 0.0;
    for (int i = 2; i < layers; ++i) {
      x[i] = std::sqrt(-2.0 * std::log(v / x[i - 1] + f));
      f = std::exp(-0.5 * x[i] * x[i]);
    }
    for (int i = 0; i < layers; ++i) ratio[i] = x[i + 1] / x[i];
  }
};

// Built once at program start rather than on first use: a function-local static would be
// checked for initialisation on every draw. No draw happens during static initialisation.
inline const Ziggurat ziggurat_tables;

// xoshiro256** 1.0 (Blackman, Vigna 2018): 32 bytes of state, period 2^256 - 1, about 1 ns per
// draw; streams from different seeds are independent for any practical run length.
class NoiseStream {
 public:
  NoiseStream(std::uint64_t scenario_seed, std::string_view source_name) {
    std::uint64_t mix = scenario_seed;
    mix = splitmix64(mix) ^ source_id(source_name);
    for (std::uint64_t& word : state_) word = splitmix64(mix);
  }

  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform on [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  // Standard normal by the ziggurat method in Doornik's form (ZIGNOR, 2005: 128 layers, the
  // layer index from bits independent of the abscissa): one 64-bit draw and a multiply in 98.8 %
  // of the calls, exp/log only in the rare wedge and tail cases.
  double normal() {
    const Ziggurat& z = ziggurat_tables;
    for (;;) {
      const std::uint64_t bits = next_u64();
      const double u = 2.0 * (static_cast<double>(bits >> 11) * 0x1.0p-53) - 1.0;
      const int i = static_cast<int>(bits & 0x7f);
      if (std::abs(u) < z.ratio[i]) return u * z.x[i];  // inside the layer's rectangle
      if (i == 0) return tail(u < 0);
      const double x = u * z.x[i];
      const double f0 = std::exp(-0.5 * (z.x[i] * z.x[i] - x * x));
      const double f1 = std::exp(-0.5 * (z.x[i + 1] * z.x[i + 1] - x * x));
      if (f1 + uniform() * (f0 - f1) < 1.0) return x;  // under the density in the wedge
    }
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  // Beyond r by Marsaglia's exponential rejection (1964).
  double tail(bool negative) {
    constexpr double r = Ziggurat::r;
    double x, y;
    do {
      x = std::log(1.0 - uniform()) / r;  // 1 - U is in (0, 1]: no log(0)
      y = std::log(1.0 - uniform());
    } while (-2.0 * y < x * x);
    return negative ? x - r : r - x;
  }

  std::uint64_t state_[4];
};

}  // namespace gnc::sim
