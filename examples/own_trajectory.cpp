// Guidance code handing its own nominal to strapdown without a file: a
// coast in a circular 500 km orbit, body axes held in LVLH, as arrays of
// samples. An accelerometer bias of 1 micro-g along body x (along-track)
// for 3000 s; the along-track error is compared with the Clohessy-Wiltshire
// closed form y = -3/2 a t^2 + 4 a/n^2 (1 - cos nt).

#include <strapdown/strapdown.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

int main() {
  using namespace strapdown;
  const Constantsd k;
  const double r = k.earth_radius_m + 500e3, n = std::sqrt(k.mu_m3_s2 / (r * r * r)), T = 3000.0;

  // The samples: what a trajectory tool or an onboard nominal gives.
  std::vector<TrajectorySampled> samples;
  for (double t = 0; t <= T; t += 10.0) {
    const double c = std::cos(n * t), s = std::sin(n * t);
    TrajectorySampled x;
    x.t_s = t;
    x.r_i << r * c, r * s, 0;
    x.v_i << -r * n * s, r * n * c, 0;
    Matrix3d C_ib;  // columns: body x (along-track), y (-orbit normal), z (nadir)
    C_ib << -s, 0, -c,
             c, 0, -s,
             0, -1, 0;
    x.q_ib = Eigen::Quaterniond(C_ib);
    x.f_b.setZero();        // coasting
    x.w_b << 0, -n, 0;      // LVLH turns once per orbit
    samples.push_back(x);
  }
  const SampledTrajectoryd coast(samples, k);

  InstrumentErrorsd package;
  package[Coefficient::bias] << 1e-6 * k.g0_m_s2, 0, 0;  // 1e-6 g, in m/s^2 (the library holds SI)
  const Propagationd p = propagate(coast, sources(package), 1.0);

  const double a = 1e-6 * k.g0_m_s2;
  const double cw = -1.5 * a * T * T + 4 * a / (n * n) * (1 - std::cos(n * T));
  const Vector3d along(-std::sin(n * T), std::cos(n * T), 0);
  const double got = along.dot(p.errors[0].dr_i);
  const double rel = std::abs(got - cw) / std::abs(cw);
  std::printf("along-track error after %.0f s: %.6f m (Clohessy-Wiltshire %.6f m, relative difference %.1e): %s\n", T,
              got, cw, rel, rel < 1e-6 ? "match" : "MISMATCH");
  return rel < 1e-6 ? 0 : 1;
}
