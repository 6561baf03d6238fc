#pragma once
// The table registry (table_registry): each table's name, help, options
// and writer (table_writers.hpp); private to strapdown::io. write_table
// flies one for the config's trajectories and propagators: tables_rk4.cpp
// and tables_cvode.cpp compile the registry for each, and tables.cpp
// (make_table) chooses.

#include "table_writers.hpp"

#ifdef STRAPDOWN_HAVE_CVODE
#include "strapdown/propagation/cvode.hpp"
#endif

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>

namespace strapdown::io {

/// One entry of the registry.
template <typename Write>
struct TableSpec {
  const char* name;
  const char* help;   ///< lines separated by '\n', no options named
  unsigned options;   ///< TableOption flags
  bool flies_rk4;     ///< flown with RK4 at the step whatever the integrator
  Write write;        ///< write(flight, notes) -> TableOutput
};
template <typename Write>
TableSpec(const char*, const char*, unsigned, bool, Write) -> TableSpec<Write>;

/// The registry, in the order the tables are listed. A writer takes a
/// TableInput of any trajectory and propagator.
inline const auto& table_registry() {
  static const auto registry = std::make_tuple(
      TableSpec{"budget", "per-coefficient injection errors and totals (memo Table 5; default)", frame_option, false,
                [](const auto& f, TableNotes&) {
                  return TableOutput{budget_csv(budget(f.trajectory, f.config.instruments, f.propagator,
                                                       f.settings.frame, aiding_of(f.config, f.settings)),
                                                f.settings.frame)};
                }},
      TableSpec{"sensitivity", "the same per unit coefficient, no totals (memo Table 3)", frame_option, false,
                [](const auto& f, TableNotes&) {
                  return TableOutput{budget_csv(sensitivity(f.trajectory, f.config.instruments, f.propagator,
                                                            f.settings.frame, aiding_of(f.config, f.settings)),
                                                f.settings.frame)};
                }},
      TableSpec{"per-source",
                "signed errors per unit coefficient, every axis\n(random terms: 1-sigma per unit PSD root)",
                frame_option, false,
                [](const auto& f, TableNotes&) {
                  return TableOutput{per_source_csv(per_source(f.trajectory, f.config.instruments, f.propagator,
                                                               f.settings.frame, aiding_of(f.config, f.settings)),
                                                    f.settings.frame)};
                }},
      TableSpec{"covariance",
                "the 6x6 injection covariance of (dR, dV), SI,\nevery term (deterministic ones as 1 sigma)",
                frame_option, false,
                [](const auto& f, TableNotes&) {
                  return TableOutput{covariance_csv(injection_covariance(f.trajectory, f.config.instruments,
                                                                         f.propagator, f.settings.frame,
                                                                         aiding_of(f.config, f.settings)),
                                                    f.settings.frame)};
                }},
      TableSpec{"dispersion",
                "the true state's dispersion at injection per\ncoefficient, the vehicle steering by its computed\n"
                "attitude (with `guidance`: the law in the loop;\nwithout: open loop), and the cutoff's and the\n"
                "propellant's changes",
                frame_option, true,
                [](const auto& f, TableNotes&) { return dispersion_table(f); }},
      TableSpec{"injection", "the nominal injection state", 0u, false,
                [](const auto& f, TableNotes&) { return injection_table(f); }},
      TableSpec{"orbit",
                "the budget's rows as orbit-element changes at\ninjection: da, dex, dey, di, draan, du,\n"
                "dperigee, dapogee (inertial elements)",
                0u, false,
                [](const auto& f, TableNotes& notes) { return orbit_table(f, notes); }},
      TableSpec{"targeting",
                "the config's `targeting` solved: each free\nparameter and each orbit condition, before\n"
                "and after (every table flies the solved\nnominal)",
                0u, true, nullptr},  // solved before any flight (the front end's run)
      TableSpec{"validation",
                "linear prediction against the nonlinear navigation\nequations, each source at 1, 10, 100, 1000 x "
                "its value\n(with `guidance`: the true dispersion against the\nguided flight, vehicle terms "
                "included)",
                threads_option, true,
                [](const auto& f, TableNotes& notes) { return validation_table(f, notes); }},
      TableSpec{"monte-carlo",
                "every coefficient drawn from N(0, value^2), nonlinear\nflights: sample RMS against the linear "
                "budget",
                frame_option | samples_option | threads_option, true,
                [](const auto& f, TableNotes& notes) { return monte_carlo_table(f, notes); }},
      TableSpec{"requirements",
                "instrument accuracy from the config's `requirements`\ntolerances: alone, balanced, and the spec's "
                "margin\n(with `guidance`: on the true dispersion)",
                0u, false,
                [](const auto& f, TableNotes&) { return requirements_table(f); }},
      TableSpec{"phases",
                "signed contribution of each coefficient during each\nstage burn and coast (with `guidance`: to the "
                "true\ndispersion)",
                frame_option, false, [](const auto& f, TableNotes&) { return phases_table(f); }},
      TableSpec{"history", "RSS errors per coefficient over time (RK4); with aiding\nthe filter's 1 sigma before and after each update;\nwith `guidance` the true dispersion", frame_option | every_option, true,
                [](const auto& f, TableNotes&) { return history_table(f); }},
      TableSpec{"trajectory",
                "the nominal as trajectory CSV (the format a config's\n`trajectory: {file: ...}` reads): a sample "
                "every\n`every` seconds and a repeated pair at each event",
                every_option, true, [](const auto& f, TableNotes&) {
                  return TableOutput{trajectory_csv(sample_trajectory(f.trajectory, f.step_s,
                                                                      f.settings.every_s.value_or(0.1)))};
                }});
  return registry;
}

/// Writes table `name` (one the registry has, other than targeting) for
/// flight f; notes what the writer leaves beside it.
template <typename Trajectory, typename Propagator>
TableOutput write_registered(const std::string& name, const TableInput<Trajectory, Propagator>& f, TableNotes& notes) {
  std::optional<TableOutput> out;
  std::apply(
      [&](const auto&... t) {
        const auto one = [&](const auto& spec) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(spec.write)>, std::nullptr_t>)
            if (!out && name == spec.name) out = spec.write(f, notes);
        };
        (one(t), ...);
      },
      table_registry());
  if (!out) throw std::invalid_argument("write_table: no writer for table '" + name + "'");
  return *out;
}

/// Writes table `name` (one the registry has, other than targeting) for
/// flight f, one per trajectory and propagator of a config: write_registered
/// compiled for RK4 (tables_rk4.cpp) and for CVODE (tables_cvode.cpp).
/// @throws std::invalid_argument for a name the registry has no writer for;
/// what the writer throws
TableOutput write_table(const std::string& name, const TableInput<Missiond, Rk4Propagatord>& f, TableNotes& notes);
TableOutput write_table(const std::string& name, const TableInput<SampledTrajectoryd, Rk4Propagatord>& f,
                        TableNotes& notes);
#ifdef STRAPDOWN_HAVE_CVODE
TableOutput write_table(const std::string& name, const TableInput<Missiond, CvodePropagator>& f, TableNotes& notes);
TableOutput write_table(const std::string& name, const TableInput<SampledTrajectoryd, CvodePropagator>& f,
                        TableNotes& notes);
#endif

}  // namespace strapdown::io
