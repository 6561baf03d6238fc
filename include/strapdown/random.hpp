#pragma once
/// @file random.hpp
/// The Monte Carlo's random numbers. Each sample has streams of its own,
/// seeded by (seed, sample index) alone, so a sample is the same whatever
/// the thread count, the order or the batch it is flown in:
/// - GaussianStream draws its coefficients (a few numbers per sample);
/// - NoiseStream draws its random terms' noise (one number per term and
///   RK4 step: about 10^5 to 10^6 per sample), fast, for many samples side
///   by side: xoshiro256++ with a ziggurat, written out here so that the
///   numbers are the same with any standard library.

#include "strapdown/pack.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

namespace strapdown {

/// N(0, 1) numbers from std::mt19937_64 and std::normal_distribution,
/// seeded by (seed, index): a Monte Carlo sample's coefficients.
class GaussianStream {
 public:
  GaussianStream(std::uint64_t seed, std::uint64_t index) {
    std::seed_seq seq{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(index), std::uint32_t(index >> 32)};
    rng_.seed(seq);
  }
  double operator()() { return normal_(rng_); }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

/// SplitMix64 (Steele, Lea and Flood 2014, as in Vigna's reference code):
/// the next output of the sequence whose state is s.
inline std::uint64_t splitmix64(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// xoshiro256++ 1.0 (Blackman and Vigna, "Scrambled linear pseudorandom
/// number generators", ACM TOMS 2021; prng.di.unimi.it), period 2^256 - 1.
class Xoshiro256pp {
 public:
  /// State from two words of seed's SplitMix64 sequence and two of
  /// stream's: one-to-one in (seed, stream), so two samples never share
  /// a state.
  explicit Xoshiro256pp(const std::array<std::uint64_t, 4>& state) : s_(state) {}
  Xoshiro256pp(std::uint64_t seed, std::uint64_t stream) {
    s_[0] = splitmix64(seed);
    s_[1] = splitmix64(seed);
    s_[2] = splitmix64(stream);
    s_[3] = splitmix64(stream);
  }
  const std::array<std::uint64_t, 4>& state() const { return s_; }
  std::uint64_t operator()() { return next(s_[0], s_[1], s_[2], s_[3]); }

  /// The generator's step on its four state words, wherever they are kept
  /// (NoiseStreams keeps each word of every lane side by side).
  static std::uint64_t next(std::uint64_t& s0, std::uint64_t& s1, std::uint64_t& s2, std::uint64_t& s3) {
    const std::uint64_t result = rotl(s0 + s3, 23) + s0;
    const std::uint64_t t = s1 << 17;
    s2 ^= s0;
    s3 ^= s1;
    s1 ^= s2;
    s0 ^= s3;
    s2 ^= t;
    s3 = rotl(s3, 45);
    return result;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_;
};

namespace detail {
/// The ziggurat of the normal density f(x) = exp(-x^2/2) in 256 layers of
/// equal area V (Marsaglia and Tsang, "The ziggurat method for generating
/// random variables", J. Stat. Softw. 5(8), 2000): x[0] = V/f(R) is the
/// base layer's width (its part beyond R stands for the tail), x[1] = R,
/// x[i+1] = f^-1(V/x[i] + f(x[i])), x[256] = 0. R and V are theirs for
/// 256 layers.
struct Ziggurat {
  static constexpr double R = 3.6541528853610088;
  static constexpr double V = 0.00492867323399;
  std::array<double, 257> x;
  std::array<double, 257> f;      ///< f(x[i])
  std::array<double, 256> ratio;  ///< x[i+1] / x[i]: below it a point is inside the curve
  Ziggurat() {
    x[0] = V / std::exp(-0.5 * R * R);
    x[1] = R;
    for (int i = 1; i < 255; ++i) x[i + 1] = std::sqrt(-2.0 * std::log(V / x[i] + std::exp(-0.5 * x[i] * x[i])));
    x[256] = 0.0;
    for (int i = 0; i <= 256; ++i) f[i] = std::exp(-0.5 * x[i] * x[i]);
    for (int i = 0; i < 256; ++i) ratio[i] = x[i + 1] / x[i];
  }
};
inline const Ziggurat& ziggurat() {
  static const Ziggurat z;
  return z;
}
}  // namespace detail

/// The purposes of a sample's streams of N(0, 1) numbers (NoiseStreams):
/// its instruments' noise, its aiding sensors' measurement noise.
constexpr std::uint64_t noise_stream = 0x6e6f697365000000ull;   // "noise"
constexpr std::uint64_t aiding_stream = 0x616964696e670000ull;  // "aiding"

/// N(0, 1) numbers by the ziggurat from xoshiro256++ for the samples in
/// the lanes of T (double: one sample; Pack<N>: N), lane l seeded by
/// (seed, first + l): a Monte Carlo sample's noise. Every draw gives each
/// lane the next number of its own sequence, the same whatever the lane
/// and for T = double. A number takes one 64-bit output: its low 8 bits
/// pick the layer, its top 52 the signed abscissa u in [-1, 1); it is
/// accepted at once when |u| is inside the layer's rectangle (98.5 % of the
/// time), for all lanes together. A lane that is not tests the layer's
/// wedge under the curve or samples the tail beyond R (Marsaglia's method,
/// 1964), drawing more numbers from its own stream only.
template <typename T>
class NoiseStreams {
 public:
  static constexpr int lanes = lanes_of<T>;

  /// Lane l draws from sample first + l's stream of `purpose` (the
  /// instruments' noise by default; another purpose, e.g. aiding_stream,
  /// gives other numbers from the same seed and sample).
  NoiseStreams(std::uint64_t seed, std::uint64_t first, std::uint64_t purpose = noise_stream) {
    for (int l = 0; l < lanes; ++l) {
      Xoshiro256pp g(seed, (first + std::uint64_t(l)) ^ purpose);
      for (int w = 0; w < 4; ++w) s_[std::size_t(w)][std::size_t(l)] = g.state()[std::size_t(w)];
    }
  }

  T operator()() {
    const detail::Ziggurat& z = table_;
    std::uint64_t bits[lanes];
    for (int l = 0; l < lanes; ++l) bits[l] = next(l);  // side by side
    T out;
    unsigned slow = 0;
    for (int l = 0; l < lanes; ++l) {
      const int i = int(bits[l] & 0xff);
      const double u = signed_uniform(bits[l]);
      lane(out, l) = u * z.x[std::size_t(i)];
      if (!(std::abs(u) < z.ratio[std::size_t(i)])) slow |= 1u << l;
    }
    for (int l = 0; slow != 0; ++l, slow >>= 1)
      if (slow & 1u) lane(out, l) = finish(l, bits[l]);
    return out;
  }

 private:
  /// xoshiro256++'s step for lane l.
  std::uint64_t next(int l) {
    const std::size_t k = std::size_t(l);
    return Xoshiro256pp::next(s_[0][k], s_[1][k], s_[2][k], s_[3][k]);
  }
  /// The top 52 bits as the mantissa of a double in [1, 2), mapped
  /// exactly onto [-1, 1) in steps of 2^-51.
  static double signed_uniform(std::uint64_t bits) {
    const std::uint64_t m = (bits >> 12) | 0x3ff0000000000000ull;
    double d;
    std::memcpy(&d, &m, sizeof d);
    return 2.0 * d - 3.0;
  }
  /// Uniform on (0, 1] from lane l's stream.
  double uniform(int l) { return double((next(l) >> 11) + 1) * 0x1.0p-53; }

  /// The rest of the ziggurat for lane l, whose number `bits` fell outside
  /// its layer's rectangle.
  double finish(int l, std::uint64_t bits) {
    const detail::Ziggurat& z = table_;
    for (;;) {
      const int i = int(bits & 0xff);
      const double u = signed_uniform(bits);
      if (std::abs(u) < z.ratio[std::size_t(i)]) return u * z.x[std::size_t(i)];
      if (i == 0) return tail(l, u < 0);
      const double x = u * z.x[std::size_t(i)];
      const double y = z.f[std::size_t(i)] + uniform(l) * (z.f[std::size_t(i + 1)] - z.f[std::size_t(i)]);
      if (y < std::exp(-0.5 * x * x)) return x;
      bits = next(l);
    }
  }
  double tail(int l, bool negative) {
    constexpr double R = detail::Ziggurat::R;
    for (;;) {
      const double a = -std::log(uniform(l)) / R;
      const double b = -std::log(uniform(l));
      if (b + b >= a * a) return negative ? -(R + a) : R + a;
    }
  }

  std::array<std::array<std::uint64_t, std::size_t(lanes)>, 4> s_;  ///< xoshiro256++'s four words, lane by lane
  const detail::Ziggurat& table_ = detail::ziggurat();
};

/// One sample's noise stream, seeded by (seed, index).
using NoiseStream = NoiseStreams<double>;

}  // namespace strapdown
