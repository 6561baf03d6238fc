#pragma once
// A plain reference for the Monte Carlo's nonlinear flights, kept in the
// tests to check the library's flights in lanes: the navigation equations
// as the library flew them one sample at a time before (release 0.8): the
// truth and one indicated flight in one 30-number Eigen vector, stepped by
// the generic Rk4 kernel, the package as Eigen products of its basis map,
// the noise's factors computed afresh at every step. It shares with the
// library only the nominal equations (nominal_derivative, gravity), the
// instrument model and the random streams.

#include "strapdown/strapdown.hpp"

#include <cmath>
#include <vector>

namespace reference {

using namespace strapdown;

/// The random terms' noise, held over each step (as InstrumentNoise).
class Noise {
 public:
  Noise(const InstrumentErrorsd& errors, NoiseStream* stream) : stream_(stream) {
    for (const RandomTerm<double>& t : random_terms(errors))
      terms_.push_back({info(t.coefficient).kind, source_input(t.coefficient, t.axis, own_axis).channel, t.value,
                        t.tau_s});
  }
  bool empty() const { return terms_.empty(); }
  void step(double h) {
    out_.setZero();
    for (Term& t : terms_) {
      double value = 0;
      switch (t.kind) {
        case Kind::white: value = t.root * std::sqrt(1.0 / h) * (*stream_)(); break;
        case Kind::gauss_markov:
          if (t.first) t.state = t.root * (*stream_)();
          else t.state = std::exp(-t.last_h / t.tau) * t.state + t.root * std::sqrt(-std::expm1(-2.0 * t.last_h / t.tau)) * (*stream_)();
          value = t.state;
          break;
        case Kind::random_walk:
          if (!t.first) t.state += t.root * std::sqrt(t.last_h) * (*stream_)();
          value = t.state;
          break;
        case Kind::deterministic: break;
      }
      t.first = false;
      t.last_h = h;
      out_(t.channel) += value;
    }
  }
  const Eigen::Matrix<double, 6, 1>& outputs() const { return out_; }

 private:
  struct Term {
    Kind kind;
    int channel;
    double root, tau, state = 0;
    bool first = true;
    double last_h = 0;
  };
  std::vector<Term> terms_;
  NoiseStream* stream_;
  Eigen::Matrix<double, 6, 1> out_ = Eigen::Matrix<double, 6, 1>::Zero();
};

/// Truth (numbers 0-14) and indicated (15-29) side by side.
class System {
 public:
  using State = Eigen::Matrix<double, 30, 1>;
  System(const Missiond& m, const InstrumentErrorsd& e, NoiseStream* s) : m_(m), sources_(sources(e)), noise_(e, s) {}
  void set_interval(const Interval<double>& iv) {
    segment_ = m_.segment(iv);
    package_ = ChannelMap<double>{};
    for (const Sourced& s : sources_) {
      const SourceInput in = input_of(s, m_);
      package_.add(in, source_weights_in(s, in, iv));
    }
  }
  void at_event(State&, double) const {}  // the memo's vehicle has no impulsive burns
  void begin_step(double h) {
    if (!noise_.empty()) noise_.step(h);
  }
  void operator()(const State& x, State& dxdt, double t) const {
    const TrueOutputs<double> in = m_.outputs(segment_, t);
    OutputErrors<double> e = package_(in.w_b, in.f_b);
    if (!noise_.empty()) {
      e.dw_b += noise_.outputs().head<3>();
      e.df_b += noise_.outputs().tail<3>();
    }
    const TrueOutputs<double> measured{in.w_b + e.dw_b, in.f_b + e.df_b};
    for (int k = 0; k < 2; ++k) {
      const TrueOutputs<double>& o = k == 0 ? in : measured;
      const layout::NavMap<const double> nav(x.data() + 15 * k);
      nominal_derivative(nav, o.w_b, o.f_b, gravity(m_.gravity, m_.constants, Vector3d(nav.r_i)).g_i,
                         layout::NavMap<double>(dxdt.data() + 15 * k));
    }
  }

 private:
  const Missiond& m_;
  std::vector<Sourced> sources_;
  Noise noise_;
  ChannelMap<double> package_;
  Missiond::Segment segment_{};
};

struct Stepper {
  Rk4<System::State> rk4;
  void do_step(System& sys, System::State& x, double t, double h) {
    sys.begin_step(h);
    rk4.do_step(sys, x, t, h);
  }
};

/// Sample `index` of the sequence of `seed`: indicated minus true at
/// injection, dR (m) then dV (m/s), inertial.
inline Eigen::Matrix<double, 6, 1> sample(const Missiond& m, const InstrumentErrorsd& sigma, std::uint64_t seed,
                                          std::uint64_t index, double step_s) {
  const InstrumentErrorsd drawn = draw_errors(sigma, seed, index);
  NoiseStream noise(seed, index);
  System::State x;
  const NavStated start = m.initial_state();
  layout::store(start, x.data());
  NavStated indicated = start;
  const Vector3d phi = initial_attitude_error(drawn);
  if (phi.norm() > 0) indicated.C_ib = indicated.C_ib * Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix();
  layout::store(indicated, x.data() + 15);
  System sys(m, drawn, &noise);
  Stepper stepper;
  integrate_timeline(make_timeline(m, step_s), stepper, sys, x);
  Eigen::Matrix<double, 6, 1> e;
  e << x.segment<3>(24) - x.segment<3>(9), x.segment<3>(27) - x.segment<3>(12);
  return e;
}

}  // namespace reference
