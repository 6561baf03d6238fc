// strapdown._strapdown: the library's front end for Python, as src/main.cpp
// is the CLI's. Configs, trajectories as arrays, the table registry
// (strapdown/io/tables.hpp) and the Monte Carlo in blocks. No physics here;
// the Python layer (python/strapdown/__init__.py) makes DataFrames of what
// this returns and holds the API's documentation.

#include "strapdown/io/config.hpp"
#include "strapdown/io/tables.hpp"
#include "strapdown/version.hpp"

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <charconv>
#include <limits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <new>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace nb = nanobind;
namespace io = strapdown::io;
using namespace nb::literals;

namespace {

/// Arrays given to Trajectory.from_arrays: the argument at fault and the
/// sample's index, beside ConfigError's message.
struct ArrayError : strapdown::ConfigError {
  ArrayError(const std::string& name, std::string argument_, std::size_t index_, const std::string& text)
      : ConfigError(name, 0, 0, argument_ + "[" + std::to_string(index_) + "]: " + text),
        argument(std::move(argument_)), index(index_) {}
  std::string argument;
  std::size_t index;
};

/// Raises the Python exception for `e` (strapdown._errors), as the CLI maps
/// errors to exit statuses (src/main.cpp `fail`): an InputError is a
/// ConfigError, an OutputError an OutputError, the rest a NumericalError; a
/// message without a file gets the config's name; OptionError is a
/// ValueError naming the option.
[[noreturn]] void raise(const std::exception& e, const std::string& config, const std::string& table) {
  if (const auto* option = dynamic_cast<const strapdown::OptionError*>(&e)) {
    PyErr_SetString(PyExc_ValueError, (option->option + ": " + option->message).c_str());
    throw nb::python_error();
  }
  if (dynamic_cast<const std::bad_alloc*>(&e)) {
    PyErr_NoMemory();
    throw nb::python_error();
  }
  const auto* error = dynamic_cast<const strapdown::Error*>(&e);
  const bool located = error && !error->file.empty();
  std::string text = located || config.empty() ? e.what() : config + ": " + e.what();
  if (dynamic_cast<const strapdown::FrameError*>(&e) && table != "orbit") text += ": use frame='inertial'";
  if (dynamic_cast<const strapdown::AidingError*>(&e)) text += " (aiding=False)";
  const char* kind = dynamic_cast<const strapdown::InputError*>(&e)    ? "ConfigError"
                     : dynamic_cast<const strapdown::OutputError*>(&e) ? "OutputError"
                                                                       : "NumericalError";
  const nb::object cls = nb::module_::import_("strapdown._errors").attr(kind);
  const nb::object value = cls(text, located ? error->file : config, error ? error->line : 0, error ? error->column : 0);
  if (const auto* a = dynamic_cast<const ArrayError*>(&e)) {
    nb::setattr(value, "argument", nb::str(a->argument.c_str()));
    nb::setattr(value, "index", nb::int_(a->index));
  }
  PyErr_SetObject(cls.ptr(), value.ptr());
  throw nb::python_error();
}

/// f() without the GIL; a C++ exception becomes the Python one (raise).
template <typename F>
auto guarded(const std::string& config, const std::string& table, F&& f) -> decltype(f()) {
  try {
    nb::gil_scoped_release unlocked;
    return f();
  } catch (const nb::python_error&) {
    throw;
  } catch (const std::exception& e) {
    raise(e, config, table);
  }
}

template <typename T>
nb::ndarray<nb::numpy, T, nb::ndim<1>> owned_array(std::vector<T> v) {
  auto* data = new std::vector<T>(std::move(v));
  nb::capsule owner(data, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::ndarray<nb::numpy, T, nb::ndim<1>>(data->data(), {data->size()}, owner);
}

/// A table's CSV (RFC 4180: a cell in quotes may hold commas and doubled
/// quotes) as its rows of cells.
std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quoted) {
      if (ch == '"' && i + 1 < text.size() && text[i + 1] == '"') cell += '"', ++i;
      else if (ch == '"') quoted = false;
      else cell += ch;
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      row.push_back(std::move(cell)), cell.clear();
    } else if (ch == '\n') {
      row.push_back(std::move(cell)), cell.clear();
      rows.push_back(std::move(row)), row.clear();
    } else if (ch != '\r') {
      cell += ch;
    }
  }
  if (!cell.empty() || !row.empty()) row.push_back(std::move(cell)), rows.push_back(std::move(row));
  return rows;
}

bool parse_integer(const std::string& c, std::int64_t& x) {
  const auto r = std::from_chars(c.data(), c.data() + c.size(), x);
  return !c.empty() && r.ec == std::errc() && r.ptr == c.data() + c.size();
}

bool parse_double(const std::string& c, double& x) {
  if (c.empty()) return false;
  char* stop = nullptr;
  x = std::strtod(c.c_str(), &stop);  // correctly rounded: the shortest text reads back exactly
  return *stop == '\0' && !std::isspace(static_cast<unsigned char>(c[0]));
}

/// A table's CSV as (name, column) pairs, each column as pandas.read_csv
/// would type it: int64 when every cell is a whole number, float64 when
/// every non-empty cell is a number (an empty one NaN), else text (an
/// empty cell None).
nb::list csv_columns(const std::string& text) {
  const std::vector<std::vector<std::string>> rows = csv_rows(text);
  nb::list out;
  if (rows.empty()) return out;
  const std::size_t n = rows.size() - 1, width = rows[0].size();
  for (std::size_t c = 0; c < width; ++c) {
    const auto cell = [&](std::size_t r) -> const std::string& {
      static const std::string none;
      return c < rows[r + 1].size() ? rows[r + 1][c] : none;
    };
    std::vector<std::int64_t> ints(n);
    bool integer = n > 0;
    for (std::size_t r = 0; r < n && integer; ++r) integer = parse_integer(cell(r), ints[r]);
    if (integer) {
      out.append(nb::make_tuple(rows[0][c], owned_array(std::move(ints))));
      continue;
    }
    std::vector<double> v(n);
    bool number = true;
    for (std::size_t r = 0; r < n && number; ++r)
      number = cell(r).empty() ? (v[r] = std::nan(""), true) : parse_double(cell(r), v[r]);
    if (number) {
      out.append(nb::make_tuple(rows[0][c], owned_array(std::move(v))));
      continue;
    }
    nb::list words;
    for (std::size_t r = 0; r < n; ++r)
      if (cell(r).empty()) words.append(nb::none());
      else words.append(nb::str(cell(r).c_str(), cell(r).size()));
    out.append(nb::make_tuple(rows[0][c], words));
  }
  return out;
}

strapdown::Frame frame_of(const std::string& f) {
  if (f == "local") return strapdown::Frame::local;
  if (f == "inertial") return strapdown::Frame::inertial;
  throw strapdown::OptionError("frame", "unknown frame '" + f + "' (local, inertial)");
}

/// Samples as a samples file holds them (in each column's unit): (names,
/// index array, one array per column).
nb::tuple samples_columns(const std::vector<strapdown::MonteCarloSample>& samples, std::uint64_t first,
                          strapdown::Frame frame) {
  std::vector<std::uint64_t> index(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) index[i] = first + i;
  nb::list names, values;
  for (std::size_t c : io::sample_columns(frame)) {
    std::vector<double> v(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i)
      v[i] = strapdown::column_value(samples[i], c) / strapdown::columns()[c].si_per_unit;
    names.append(strapdown::columns()[c].name);
    values.append(owned_array(std::move(v)));
  }
  return nb::make_tuple(owned_array(std::move(index)), names, values);
}

nb::dict run_dict(const io::SampleRun& r) {
  nb::dict d;
  d["version"] = r.version;
  d["seed"] = r.seed;
  d["step_s"] = r.step_s;
  d["frame"] = io::frame_name(r.frame);
  d["fingerprint"] = io::hex64(r.fingerprint);
  return d;
}

using Vector = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Rows = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;

/// Trajectory.from_arrays: the samples, checked as the CSV reader checks
/// them (check_samples), each fault named by its argument and index.
io::TrajectoryFile trajectory_from_arrays(const std::string& name, Vector t, Rows r, Rows v, Rows q,
                                          std::optional<Rows> f, std::optional<Rows> w) {
  const std::size_t n = t.shape(0);
  const auto shape = [&](const char* arg, const Rows& a, std::size_t columns) {
    if (a.shape(0) != n || a.shape(1) != columns)
      throw strapdown::ConfigError(name, 0, 0, std::string(arg) + " has shape (" + std::to_string(a.shape(0)) + ", " +
                                                   std::to_string(a.shape(1)) + "), expected (" + std::to_string(n) +
                                                   ", " + std::to_string(columns) + ") (N = len(t))");
  };
  shape("r", r, 3);
  shape("v", v, 3);
  shape("q", q, 4);
  if (bool(f) != bool(w))
    throw strapdown::ConfigError(name, 0, 0, "f and w go together: give both, or neither (then they are derived)");
  if (f) shape("f", *f, 3), shape("w", *w, 3);
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(t(i))) throw ArrayError(name, "t", i, "not a finite number");
  const std::pair<const char*, const Rows*> rows[] = {{"r", &r}, {"v", &v}, {"q", &q}, {"f", f ? &*f : nullptr},
                                                      {"w", w ? &*w : nullptr}};
  for (const auto& [arg, a] : rows)
    if (a)
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k = 0; k < a->shape(1); ++k)
          if (!std::isfinite((*a)(i, k))) throw ArrayError(name, arg, i, "not a finite number");
  io::TrajectoryFile out;
  out.has_outputs = bool(f);
  out.samples.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    strapdown::TrajectorySampled& s = out.samples[i];
    s.t_s = t(i);
    s.r_i << r(i, 0), r(i, 1), r(i, 2);
    s.v_i << v(i, 0), v(i, 1), v(i, 2);
    s.q_ib = Eigen::Quaterniond(q(i, 0), q(i, 1), q(i, 2), q(i, 3));
    if (f) {
      s.f_b << (*f)(i, 0), (*f)(i, 1), (*f)(i, 2);
      s.w_b << (*w)(i, 0), (*w)(i, 1), (*w)(i, 2);
    }
  }
  try {
    strapdown::check_samples(out.samples, out.has_outputs);
  } catch (const strapdown::TrajectoryError& e) {
    const char* arg = e.text.find("quaternion") != std::string::npos ? "q"
                      : e.text.find("position") != std::string::npos ? "r"
                                                                      : "t";
    throw ArrayError(name, arg, e.sample, e.text);
  }
  return out;
}

/// The samples as a samples file holds them, read back into a SamplesFile
/// (the Python package's samples DataFrame, for the summary table).
io::SamplesFile samples_file(const std::string& name, const io::SampleRun& run,
                             nb::ndarray<const std::uint64_t, nb::ndim<1>, nb::c_contig, nb::device::cpu> index,
                             const std::vector<Vector>& values) {
  const std::vector<std::size_t> cols = io::sample_columns(run.frame);
  if (values.size() != cols.size())
    throw strapdown::ConfigError(name, 0, 0, "the samples have " + std::to_string(values.size()) + " error columns; frame " +
                                                 io::frame_name(run.frame) + " has " + std::to_string(cols.size()) +
                                                 " (" + io::samples_header(run.frame) + ")");
  io::SamplesFile file;
  file.name = name;
  file.run = run;
  const std::size_t n = index.shape(0);
  for (const Vector& v : values)
    if (v.shape(0) != n) throw strapdown::ConfigError(name, 0, 0, "the sample columns differ in length");
  file.samples.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    file.index.push_back(index(i));
    file.line.push_back(int(i) + 1);  // the row, for messages
    for (std::size_t k = 0; k < cols.size(); ++k)
      strapdown::column_ref(file.samples[i], cols[k]) = values[k](i) * strapdown::columns()[cols[k]].si_per_unit;
  }
  return file;
}

io::SampleRun run_of(const nb::dict& d) {
  io::SampleRun r;
  r.version = nb::cast<std::string>(d["version"]);
  r.seed = nb::cast<std::uint64_t>(d["seed"]);
  r.step_s = nb::cast<double>(d["step_s"]);
  r.frame = frame_of(nb::cast<std::string>(d["frame"]));
  const std::string fp = nb::cast<std::string>(d["fingerprint"]);
  char* stop = nullptr;
  r.fingerprint = std::strtoull(fp.c_str(), &stop, 16);
  if (fp.size() != 16 || *stop != '\0') throw strapdown::OptionError("fingerprint", "must be 16 hex digits, not '" + fp + "'");
  return r;
}

/// The package of `cfg` as the `instruments` section of a config would
/// give it: every term that is not zero under its base key, in its config
/// unit (format_in_unit's text read back), and each Gauss-Markov term's
/// correlation time.
nb::dict instruments_dict(const io::Config& cfg) {
  const double g0 = cfg.constants().g0_m_s2;
  const auto value = [](double si, double per_unit) { return std::strtod(io::format_in_unit(si, per_unit).c_str(), nullptr); };
  nb::dict out;
  for (strapdown::Coefficient c : strapdown::all_coefficients()) {
    if (!cfg.instruments.configured(c)) continue;
    const strapdown::CoefficientInfo& in = strapdown::info(c);
    const double f = strapdown::si_per_unit(c, g0);
    nb::list v;
    if (in.shape == strapdown::Shape::matrix) {
      for (int i = 0; i < 3; ++i) {
        nb::list row;
        for (int j = 0; j < 3; ++j) row.append(value(cfg.instruments.matrix(c)(i, j), f));
        v.append(row);
      }
    } else {
      for (int i = 0; i < 3; ++i) v.append(value(cfg.instruments[c](i), f));
    }
    if (in.group == strapdown::Group::alignment) {
      out[in.key] = v;
      continue;
    }
    const char* group = strapdown::group_name(in.group);
    if (!out.contains(group)) out[group] = nb::dict();
    nb::dict g = nb::cast<nb::dict>(out[group]);
    g[in.key] = v;
    if (in.kind == strapdown::Kind::gauss_markov) {
      nb::list tau;
      for (int i = 0; i < 3; ++i) tau.append(cfg.instruments.tau(c)(i));
      g["bias_correlation_s"] = tau;
    }
  }
  return out;
}

struct TableArgs {
  std::string frame;  // empty: the default
  std::optional<std::string> integrator;
  std::optional<double> step_s;
  std::optional<std::size_t> samples;
  std::optional<std::uint64_t> seed;
  std::optional<double> every_s;
  std::optional<unsigned> threads;
  bool aiding = true;  // false: the config flown unaided (aiding=False)
};

io::TableRequest request_of(const std::string& table, const TableArgs& a) {
  io::TableRequest q;
  q.table = table;
  q.integrator = a.integrator;
  q.step_s = a.step_s;
  if (!a.frame.empty()) q.settings.frame = frame_of(a.frame);
  if (a.samples) q.settings.samples = *a.samples;
  if (a.seed) q.settings.seed = *a.seed;
  q.settings.every_s = a.every_s;
  q.settings.threads = a.threads.value_or(0);
  q.settings.aiding = a.aiding;
  return q;
}

/// The config: loading, its changes, its instruments and summary.
void bind_config(nb::module_& m) {
  nb::class_<io::Config>(m, "Config")
      .def_ro("path", &io::Config::path)
      .def_ro("base_dir", &io::Config::base_dir)
      .def_ro("title", &io::Config::title)
      .def_prop_ro("is_trajectory", [](const io::Config& c) { return c.trajectory() != nullptr; })
      .def_prop_ro("is_guided", [](const io::Config& c) { return bool(c.guidance); })
      .def_prop_ro("warnings", [](const io::Config& c) {
        std::vector<std::string> w;
        for (const io::ConfigWarning& x : c.warnings) w.push_back(x.text);
        return w;
      })
      .def_prop_ro("step_s", [](const io::Config& c) { return c.integration.step_s; });

  m.def("parse_config", [](const std::string& text, const std::string& name, const std::string& base_dir) {
    return guarded(name, "", [&] { return io::parse_config(text, name, base_dir); });
  });
  m.def("load_config", [](const std::string& path) { return guarded(path, "", [&] { return io::load_config(path); }); });
  m.def("with_instruments",
        [](const io::Config& cfg, const std::string& text, const std::string& name, const std::string& base_dir) {
          return guarded(name, "", [&] { return io::with_instruments(cfg, text, name, base_dir); });
        });
  m.def("with_trajectory", [](const io::Config& cfg, const io::TrajectoryFile& f, const std::string& name,
                              const std::string& gravity, std::optional<double> end_s,
                              std::optional<double> max_force_error, const std::string& axis) {
    return guarded(name, "", [&] {
      const std::optional<strapdown::GravityModel> model = io::gravity_model_named(gravity);
      if (!model) throw strapdown::OptionError("gravity", "unknown gravity '" + gravity + "' (point_mass, j2)");
      const std::optional<int> a = io::g_sensitive_axis_named(axis);
      if (!a) throw strapdown::OptionError("g_sensitive_axis", "unknown g_sensitive_axis '" + axis + "' (own, x, y, z)");
      try {
        return io::with_trajectory(cfg, f, name, *model, end_s.value_or(std::numeric_limits<double>::quiet_NaN()),
                                   max_force_error.value_or(strapdown::default_max_force_error_m_s2), *a);
      } catch (const strapdown::OptionError& e) {
        if (e.option == "end_s") throw;
        throw strapdown::ConfigError(name, 0, 0, e.message);  // the samples' fault, as in a config
      }
    });
  });
  m.def("instruments", [](const io::Config& cfg) { return instruments_dict(cfg); });
  m.def("config_summary", [](const io::Config& cfg, std::optional<std::string> integrator, std::optional<double> step_s) {
    return guarded(cfg.path, "", [&] {
      return io::config_summary(cfg, integrator.value_or(cfg.integration.method), step_s.value_or(cfg.integration.step_s));
    });
  });
}

/// Trajectory files and arrays.
void bind_trajectory(nb::module_& m) {
  nb::class_<io::TrajectoryFile>(m, "TrajectoryFile")
      .def_prop_ro("size", [](const io::TrajectoryFile& f) { return f.samples.size(); })
      .def_ro("has_outputs", &io::TrajectoryFile::has_outputs)
      .def("arrays", [](const io::TrajectoryFile& f) {
        const std::size_t n = f.samples.size();
        const auto rows = [&](std::size_t columns, auto get) {
          auto* data = new std::vector<double>(n * columns);
          for (std::size_t i = 0; i < n; ++i) get(f.samples[i], data->data() + i * columns);
          nb::capsule owner(data, [](void* p) noexcept { delete static_cast<std::vector<double>*>(p); });
          return nb::ndarray<nb::numpy, double, nb::ndim<2>>(data->data(), {n, columns}, owner);
        };
        std::vector<double> t(n);
        for (std::size_t i = 0; i < n; ++i) t[i] = f.samples[i].t_s;
        nb::dict d;
        d["t"] = owned_array(std::move(t));
        d["r"] = rows(3, [](const auto& s, double* o) { std::memcpy(o, s.r_i.data(), 3 * sizeof(double)); });
        d["v"] = rows(3, [](const auto& s, double* o) { std::memcpy(o, s.v_i.data(), 3 * sizeof(double)); });
        d["q"] = rows(4, [](const auto& s, double* o) {
          o[0] = s.q_ib.w(), o[1] = s.q_ib.x(), o[2] = s.q_ib.y(), o[3] = s.q_ib.z();
        });
        if (f.has_outputs) {
          d["f"] = rows(3, [](const auto& s, double* o) { std::memcpy(o, s.f_b.data(), 3 * sizeof(double)); });
          d["w"] = rows(3, [](const auto& s, double* o) { std::memcpy(o, s.w_b.data(), 3 * sizeof(double)); });
        }
        return d;
      });
  m.def("trajectory_from_arrays", [](const std::string& name, Vector t, Rows r, Rows v, Rows q, std::optional<Rows> f,
                                     std::optional<Rows> w) {
    return guarded(name, "", [&] { return trajectory_from_arrays(name, t, r, v, q, f, w); });
  });
  m.def("read_trajectory_csv",
        [](const std::string& path) { return guarded(path, "", [&] { return io::read_trajectory_csv(path); }); });
}

/// The tables and their options, and writing a text file.
void bind_tables(nb::module_& m) {
  m.def("tables", [] {
    std::vector<std::tuple<std::string, std::string, unsigned, bool>> out;
    for (const io::TableInfo& t : io::tables()) out.emplace_back(t.name, t.help, t.options, t.flies_rk4);
    return out;
  });
  m.attr("frame_option") = unsigned(io::frame_option);
  m.attr("samples_option") = unsigned(io::samples_option);
  m.attr("threads_option") = unsigned(io::threads_option);
  m.attr("every_option") = unsigned(io::every_option);

  nb::class_<TableArgs>(m, "TableArgs")
      .def(nb::init<>())
      .def_rw("frame", &TableArgs::frame)
      .def_rw("integrator", &TableArgs::integrator, nb::arg().none())
      .def_rw("step_s", &TableArgs::step_s, nb::arg().none())
      .def_rw("samples", &TableArgs::samples, nb::arg().none())
      .def_rw("seed", &TableArgs::seed, nb::arg().none())
      .def_rw("every_s", &TableArgs::every_s, nb::arg().none())
      .def_rw("threads", &TableArgs::threads, nb::arg().none())
      .def_rw("aiding", &TableArgs::aiding);

  // (columns, warnings): the table's CSV as typed columns, and what the CLI
  // would print on stderr beside it.
  m.def("table", [](const io::Config& cfg, const std::string& name, const TableArgs& args) {
    io::TableNotes notes;
    const std::string csv = guarded(cfg.path, name, [&] { return io::make_table(cfg, request_of(name, args), notes).table; });
    return nb::make_tuple(csv_columns(csv), io::warnings(notes));
  });
  m.def("table_csv", [](const io::Config& cfg, const std::string& name, const TableArgs& args) {
    io::TableNotes notes;
    return guarded(cfg.path, name, [&] { return io::make_table(cfg, request_of(name, args), notes).table; });
  });

  m.def("write_text_file", [](const std::string& path, const std::string& text) {
    guarded(path, "", [&] { io::write_text_file(path, text); });
  });
}

/// The sharded Monte Carlo: its run, the summary of saved samples, samples files.
void bind_monte_carlo(nb::module_& m) {
  nb::class_<io::MonteCarloRun>(m, "MonteCarloRun")
      .def_prop_ro("run", [](const io::MonteCarloRun& r) { return run_dict(r.run); })
      .def("fly", [](const io::MonteCarloRun& r, std::uint64_t first, std::size_t count, unsigned threads) {
        const auto samples = guarded(r.config.path, "monte-carlo", [&] { return r.fly(first, count, threads); });
        return samples_columns(samples, first, r.run.frame);
      });
  m.def("prepare_monte_carlo", [](const io::Config& cfg, std::optional<double> step_s, std::uint64_t seed,
                                  const std::string& frame, bool aiding) {
    return guarded(cfg.path, "monte-carlo",
                   [&] { return io::prepare_monte_carlo(cfg, step_s, seed, frame_of(frame), aiding); });
  });
  // The monte-carlo table of saved samples (--samples-in's), flown as
  // `args` says (integrator) with the run's seed, step and frame.
  m.def("monte_carlo_summary",
        [](const io::Config& cfg, const std::string& name, const nb::dict& run,
           nb::ndarray<const std::uint64_t, nb::ndim<1>, nb::c_contig, nb::device::cpu> index,
           const std::vector<Vector>& values, TableArgs args) {
          io::SampleRun r;
          try {
            r = run_of(run);
          } catch (const std::exception& e) {
            raise(e, cfg.path, "monte-carlo");
          }
          const std::string csv = guarded(cfg.path, "monte-carlo", [&] {
            args.frame = io::frame_name(r.frame);
            args.step_s = r.step_s;
            args.seed = r.seed;
            io::TableRequest q = request_of("monte-carlo", args);
            q.settings.samples_read.push_back(samples_file(name, r, index, values));
            io::TableNotes notes;
            return io::make_table(cfg, q, notes).table;
          });
          return csv_columns(csv);
        });
  m.def("read_samples", [](const std::string& path) {
    const io::SamplesFile f = guarded(path, "", [&] { return io::read_samples_csv(path); });
    nb::tuple cols = samples_columns(f.samples, 0, f.run.frame);
    return nb::make_tuple(run_dict(f.run), owned_array(std::vector<std::uint64_t>(f.index)), cols[1], cols[2]);
  });
  m.def("samples_csv", [](const nb::dict& run, nb::ndarray<const std::uint64_t, nb::ndim<1>, nb::c_contig, nb::device::cpu> index,
                          const std::vector<Vector>& values) {
    // A samples DataFrame as --samples-out writes it, in its index order.
    std::string out;
    try {
      const io::SampleRun r = run_of(run);
      const io::SamplesFile f = samples_file("samples", r, index, values);
      out = io::sample_run_line(r) + "\n" + io::samples_header(r.frame) + "\n";
      for (std::size_t i = 0; i < f.samples.size(); ++i) {  // the values as given (in the columns' units)
        out += std::to_string(f.index[i]);
        for (const Vector& v : values) out += "," + io::format_number(v(i));
        out += '\n';
      }
    } catch (const std::exception& e) {
      raise(e, "", "monte-carlo");
    }
    return out;
  });
}

}  // namespace

NB_MODULE(_strapdown, m) {
  m.doc() = "The C++ core of the strapdown package (use the package, not this module)";
  m.attr("version") = strapdown::version;
  m.attr("have_cvode") = io::cvode_available();

  bind_config(m);
  bind_trajectory(m);
  bind_tables(m);
  bind_monte_carlo(m);
}
