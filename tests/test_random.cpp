// The Monte Carlo's random numbers (random.hpp): the generators against
// outputs that other implementations wrote, the normal numbers against the
// normal distribution's closed form, and the lanes against one stream.

#include "support.hpp"

#include "strapdown/random.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

using namespace strapdown;

TEST_CASE("SplitMix64 gives the reference outputs", "[random]") {
  // Seed 0: the first outputs of Vigna's splitmix64.c, as pinned by the
  // tests of several other projects; seed 1234567: the same reference.
  std::uint64_t s = 0;
  CHECK(splitmix64(s) == 0xe220a8397b1dcdafull);
  CHECK(splitmix64(s) == 0x6e789e6aa1b965f4ull);
  CHECK(splitmix64(s) == 0x06c45d188009454full);
  s = 1234567;
  CHECK(splitmix64(s) == 6457827717110365317ull);
  CHECK(splitmix64(s) == 3203168211198807973ull);
  CHECK(splitmix64(s) == 9817491932198370423ull);
}

TEST_CASE("xoshiro256++ gives the outputs of another implementation", "[random]") {
  // From the state (0, 0, 0, 1): the first ten outputs that xoshiro-fortran
  // (DSCF-1224/xoshiro-fortran, test/README.md) lists for xoshiro256++.
  Xoshiro256pp g(std::array<std::uint64_t, 4>{0, 0, 0, 1});
  const std::uint64_t expected[] = {0x0000000000800000ull, 0x0000000000800011ull, 0x0002200000800011ull,
                                    0x0002200044000020ull, 0x00022000448008A1ull, 0x01102100802208A0ull,
                                    0x0114002284200880ull, 0x0402896644A64095ull, 0x8A14A0A244ACC891ull,
                                    0x8C88BA4680B20495ull};
  for (std::uint64_t e : expected) CHECK(g() == e);
}

namespace {
double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
}  // namespace

TEST_CASE("the noise stream's numbers are N(0, 1)", "[random]") {
  // Against the closed form Phi(x) = erfc(-x/sqrt 2)/2, over n draws of one
  // stream: the Kolmogorov-Smirnov distance below 1.95/sqrt(n) (its 0.1 %
  // point), mean and variance within 4 standard errors, and the fractions
  // beyond the ziggurat's R = 3.654 (drawn by the tail method) and beyond
  // 4.5 within 4 sigma of their binomial counts. Under the sanitizers n is
  // ten times smaller; the bars scale with it.
  const std::size_t n = test::sanitized ? 200000 : 2000000;
  NoiseStream z(20261218, 7);
  std::vector<double> x(n);
  for (double& v : x) v = z();
  double mean = 0, var = 0;
  for (double v : x) mean += v;
  mean /= double(n);
  for (double v : x) var += (v - mean) * (v - mean);
  var /= double(n - 1);
  CHECK(std::abs(mean) < 4 / std::sqrt(double(n)));
  CHECK(std::abs(var - 1) < 4 * std::sqrt(2.0 / double(n)));
  const auto check_tail = [&](double beyond) {
    const double p = std::erfc(beyond / std::sqrt(2.0));  // P(|x| > beyond)
    const double count = double(std::count_if(x.begin(), x.end(), [&](double v) { return std::abs(v) > beyond; }));
    INFO("beyond " << beyond << ": " << count << " against " << n * p);
    CHECK(std::abs(count - double(n) * p) < 4 * std::sqrt(double(n) * p * (1 - p)));
  };
  check_tail(detail::Ziggurat::R);
  check_tail(2.0);
  if (!test::sanitized) check_tail(4.5);
  std::sort(x.begin(), x.end());
  double d = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double F = normal_cdf(x[i]);
    d = std::max({d, std::abs(F - double(i) / double(n)), std::abs(F - double(i + 1) / double(n))});
  }
  INFO("Kolmogorov-Smirnov distance " << d);
  CHECK(d < 1.95 / std::sqrt(double(n)));
}

TEST_CASE("each lane of the noise streams is its sample's own stream", "[random]") {
  // Lane l of NoiseStreams<Pack<8>>(seed, first) gives bit for bit the
  // numbers of NoiseStreams<double>(seed, first + l), over enough draws
  // that every lane takes the ziggurat's slower paths many times; and
  // two samples' streams are uncorrelated (|r| below 4/sqrt(n)).
  const std::size_t n = test::sanitized ? 20000 : 200000;
  NoiseStreams<Pack<8>> lanes(42, 100);
  std::vector<NoiseStream> one;
  for (int l = 0; l < 8; ++l) one.emplace_back(42, 100 + l);
  std::size_t mismatches = 0;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Pack<8> p = lanes();
    for (int l = 0; l < 8; ++l) mismatches += p[l] != one[std::size_t(l)]();
    sxy += p[0] * p[1];
    sxx += p[0] * p[0];
    syy += p[1] * p[1];
  }
  CHECK(mismatches == 0);
  CHECK(std::abs(sxy / std::sqrt(sxx * syy)) < 4 / std::sqrt(double(n)));
  NoiseStream a(42, 100), b(43, 100), c(42, 100);
  CHECK(a() != b());
  CHECK(NoiseStream(42, 100)() == c());
}
