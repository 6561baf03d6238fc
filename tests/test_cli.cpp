// The strapdown_budget executable: tables, headers, exit statuses, and no
// partial output on failure (docs/csv.md).

#include "support.hpp"
#include "strapdown/analysis/export.hpp"
#include "strapdown/io/ccsds.hpp"
#include "strapdown/io/csv.hpp"
#include "strapdown/io/tables.hpp"

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Run {
  int status;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const fs::path& scratch() { return test::scratch_dir(); }

Run run(const std::string& args) {
  const fs::path out = scratch() / "stdout", err = scratch() / "stderr";
  const std::string cmd = std::string("'") + STRAPDOWN_BUDGET_EXE + "' " + args + " > '" +
                          out.string() + "' 2> '" + err.string() + "' < /dev/null";
  const int raw = std::system(cmd.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
}

fs::path write_config(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::string cell;
  for (char ch : row + ",") {
    if (ch == ',') out.push_back(cell), cell.clear();
    else cell += ch;
  }
  return out;
}

const std::string nominal = test::source_path("configs/nominal.yaml");

}  // namespace

TEST_CASE("every table has its exact header and row count", "[cli]") {
  struct Case {
    const char* table;
    std::string header;
    std::size_t rows;
  };
  const Case cases[] = {
      {"budget", strapdown::io::budget_header(), 12},
      {"sensitivity", strapdown::io::budget_header(), 8},
      {"per-source", strapdown::io::per_source_header(), 24},
      {"injection", strapdown::io::injection_header, 17},  // inclination ... apogee: 5 rows
      {"validation --step 0.05", strapdown::io::validation_header, 17 * 4},
      {"monte-carlo --samples 4 --step 0.02", strapdown::io::budget_header(), 3},
      {"phases", strapdown::io::phases_header(), 7 * 7},
      {"history --every 90", strapdown::io::history_header(), 7 * 10},
      {"covariance", strapdown::io::covariance_header(), 6},
      {"orbit", strapdown::io::orbit_header, 12},  // the budget's rows
      {"dispersion", strapdown::io::dispersion_header(), 12},  // the budget's rows
  };
  // The headers as docs/csv.md spells them.
  CHECK(std::string(strapdown::io::budget_header()) ==
        "group,coefficient,value_x,value_y,value_z,unit,dVv_m_s,dVh_m_s,dVc_m_s,dRv_km,dRh_km,dRc_km,dH_km,E,da_km,de,dplane_deg");
  CHECK(strapdown::io::dispersion_header() == strapdown::io::budget_header() + ",dtc_s,dprop_kg");
  CHECK(std::string(strapdown::io::orbit_header) ==
        "group,coefficient,da_km,dex,dey,di_deg,draan_deg,du_deg,dperigee_km,dapogee_km");
  CHECK(std::string(strapdown::io::validation_header) ==
        "group,coefficient,axis,value,scale,linear_dR_m,linear_dV_m_s,nonlinear_dR_m,nonlinear_dV_m_s,rel_diff");
  CHECK(std::string(strapdown::io::per_source_header()) ==
        "group,coefficient,axis,unit,dVv_m_s,dVh_m_s,dVc_m_s,dRv_km,dRh_km,dRc_km,da_km,de,dplane_deg");
  CHECK(strapdown::io::history_header() == "t_s,group,coefficient,dVv_m_s,dVh_m_s,dVc_m_s,dRv_km,dRh_km,dRc_km");
  CHECK(strapdown::io::covariance_header() == "component,dRv_m,dRh_m,dRc_m,dVv_m_s,dVh_m_s,dVc_m_s");
  CHECK(strapdown::io::covariance_header(strapdown::Frame::inertial) ==
        "component,dRx_m,dRy_m,dRz_m,dVx_m_s,dVy_m_s,dVz_m_s");
  CHECK(strapdown::io::phases_header() ==
        "group,coefficient,phase,value_x,value_y,value_z,unit,dVv_m_s,dVh_m_s,dVc_m_s,dRv_km,dRh_km,dRc_km,dH_km,E,"
        "da_km,de,dplane_deg");
  // Under the sanitizers (ten times slower) at 0.05 s: headers and row
  // counts do not depend on the step.
  const std::string step = test::sanitized ? " --step 0.05" : "";
  for (const Case& c : cases) {
    INFO("--table " << c.table);
    const Run r = run(std::string("--table ") + c.table + step + " '" + nominal + "'");
    CHECK(r.status == 0);
    const std::vector<std::string> ls = lines(r.out);
    REQUIRE(ls.size() == c.rows + 1);
    CHECK(ls[0] == c.header);
    const std::size_t commas = std::count(ls[0].begin(), ls[0].end(), ',');
    for (const std::string& l : ls) CHECK(std::size_t(std::count(l.begin(), l.end(), ',')) == commas);
  }
}

TEST_CASE("the library's make_table writes the CLI's tables, byte for byte", "[cli]") {
  // The CLI is a front end of io::make_table: the same request gives the
  // same CSV (the expected value is the executable's stdout).
  namespace io = strapdown::io;
  const std::string path = test::source_path("configs/nominal.yaml");
  const io::Config cfg = test::load_config(path);
  for (const char* table : {"budget", "per-source", "injection", "orbit"}) {
    INFO(table);
    io::TableRequest request;
    request.table = table;
    request.step_s = 0.05;
    io::TableNotes notes;
    const Run cli = run(std::string("--table ") + table + " --step 0.05 '" + path + "'");
    REQUIRE(cli.status == 0);
    CHECK(io::make_table(cfg, request, notes).table == cli.out);
  }
  // An `every` the step grid does not hold is the request's fault, named
  // as the option (the CLI's exit 2, "--every: ...").
  io::TableRequest history;
  history.table = "history";
  history.settings.every_s = 0.015;
  io::TableNotes notes;
  try {
    (void)io::make_table(cfg, history, notes);
    FAIL("no OptionError");
  } catch (const strapdown::OptionError& e) {
    CHECK(e.option == "every");
  }
  const Run bad = run("--table history --every 0.015 '" + path + "'");
  CHECK(bad.status == 2);
  CHECK(bad.err.find("--every: ") != std::string::npos);
}

TEST_CASE("the default table is the budget, ending with the totals", "[cli]") {
  const Run r = run("'" + nominal + "'");
  REQUIRE(r.status == 0);
  const std::vector<std::string> ls = lines(r.out);
  REQUIRE(ls.size() == 13);  // header, 8 coefficients, 4 totals
  CHECK(ls[1].rfind("gyro,e0,0.1,0.1,0.1,deg/h,", 0) == 0);
  CHECK(ls[8].rfind("alignment,misalignment,0,0,0,deg,", 0) == 0);
  CHECK(ls[9].rfind("gyro,total,,,,,", 0) == 0);
  CHECK(ls[10].rfind("accelerometer,total,,,,,", 0) == 0);
  CHECK(ls[11].rfind("alignment,total,,,,,", 0) == 0);
  CHECK(ls[12].rfind("all,total,,,,,", 0) == 0);
  // Same numbers as the library computes, to rounding: the compiler may
  // contract a multiply-add into an FMA differently in the two programs.
  const strapdown::io::Config& cfg = test::nominal_config();
  const std::vector<std::string> lib = lines(strapdown::io::budget_csv(strapdown::budget(cfg.mission(), cfg.instruments, cfg.integration.step_s)));
  REQUIRE(lib.size() == ls.size());
  for (std::size_t i = 1; i < ls.size(); ++i) {
    const std::vector<std::string> a = cells(ls[i]), b = cells(lib[i]);
    REQUIRE(a.size() == b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      INFO(ls[i] << " cell " << k);
      if (k < 6) CHECK(a[k] == b[k]);
      else CHECK(std::stod(a[k]) == Approx(std::stod(b[k])).epsilon(1e-13).margin(1e-15));
    }
  }
}

TEST_CASE("the -o flag writes the same table and --step changes the step", "[cli]") {
  const fs::path out = scratch() / "table5.csv";
  fs::remove(out);
  const Run r = run("-o '" + out.string() + "' '" + nominal + "'");
  CHECK(r.status == 0);
  CHECK(r.out.empty());
  CHECK(slurp(out) == run("'" + nominal + "'").out);
  const Run coarse = run("--step 0.02 --table injection '" + nominal + "'");
  CHECK(coarse.status == 0);
  CHECK(coarse.out.find("rk4_steps,40500,") != std::string::npos);
}

TEST_CASE("the CVODE integrator from the command line and from the config", "[cli]") {
#ifdef STRAPDOWN_HAVE_CVODE
  const Run r = run("--integrator cvode --table injection '" + nominal + "'");
  CHECK(r.status == 0);
  CHECK(r.out.find("\ncvode_steps,") != std::string::npos);
  CHECK(r.out.find("rk4_steps") == std::string::npos);
  std::string text = slurp(nominal);
  text.replace(text.find("method: rk4, step_s: 0.01"), 25, "method: cvode, rtol: 1e-9");
  const fs::path cv = write_config("cvode.yaml", text);
  const Run fromcfg = run("--table injection '" + cv.string() + "'");
  CHECK(fromcfg.status == 0);
  CHECK(fromcfg.out.find("\ncvode_steps,") != std::string::npos);
  // The flag wins over the config.
  CHECK(run("--integrator rk4 --table injection '" + cv.string() + "'").out.find("\nrk4_steps,81000,") != std::string::npos);
#else
  const Run r = run("--integrator cvode '" + nominal + "'");
  CHECK(r.status == 2);
  CHECK(r.err.find("no SUNDIALS") != std::string::npos);
#endif
}

TEST_CASE("the requirements table needs tolerances in the config", "[cli]") {
  const Run none = run("--table requirements '" + nominal + "'");
  CHECK(none.status == 3);
  CHECK(none.out.empty());
  CHECK(none.err.find("'requirements' section") != std::string::npos);
  const fs::path cfg = write_config("req.yaml", slurp(nominal) + "requirements: {dVv_m_s: 5.0, dVh_m_s: 5.0, dVc_m_s: 10.0, dRv_km: 2.0, dH_km: 5.0}\n");
  const Run r = run("--table requirements '" + cfg.string() + "'");
  CHECK(r.status == 0);
  const std::vector<std::string> ls = lines(r.out);
  REQUIRE(ls.size() == 1 + 7 + 1);
  CHECK(ls[0] == strapdown::io::requirements_header);
  CHECK(ls[8].rfind("all,spec_scale,,,,", 0) == 0);
  const fs::path bad = write_config("badreq.yaml", slurp(nominal) + "requirements: {dH_m: 5.0}\n");
  const Run b = run("--table requirements '" + bad.string() + "'");
  CHECK(b.status == 3);
  CHECK(b.err.find("did you mean 'dH_km'") != std::string::npos);
}

TEST_CASE("another vehicle: three stages, roll and yaw rates, 70 deg", "[cli]") {
  const Run r = run("'" + test::source_path("configs/three_stage_roll_yaw.yaml") + "'");
  CHECK(r.status == 0);
  CHECK(r.err.empty());
  CHECK(lines(r.out).size() == 13);
}

TEST_CASE("help, version and usage errors", "[cli]") {
  const Run help = run("--help");
  CHECK(help.status == 0);
  for (const char* word : {"budget", "sensitivity", "per-source", "injection", "--step", "Exit status"})
    CHECK(help.out.find(word) != std::string::npos);
  const Run version = run("--version");
  CHECK(version.status == 0);
  CHECK(version.out.rfind("strapdown_budget ", 0) == 0);
  for (const char* args : {"", "--table nonsense x.yaml", "--step -1 x.yaml", "--step", "--bogus x.yaml",
                           "a.yaml b.yaml", "--samples 0 x.yaml", "--seed -3 x.yaml", "--threads two x.yaml", "--every 0 x.yaml"}) {
    INFO("args: " << args);
    const Run r = run(args);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(r.err.rfind("strapdown_budget: ", 0) == 0);
  }
}

TEST_CASE("every class of bad config: exit 3, FILE:LINE:COL, no output, -o untouched", "[cli]") {
  const std::string launch = "launch: {elevation_deg: 80.0}\n";
  const std::string stage_line =
      "  - {total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 60.0}\n";
  const std::string base = launch + "stages:\n" + stage_line;
  const auto with_stage = [&](const std::string& fields) { return launch + "stages:\n  - {" + fields + "}\n"; };
  std::string bomb = base + "a0: &a0 [x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 10; ++i)
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [*a" + std::to_string(i - 1) + ", *a" +
            std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + "]\n";
  struct Case {
    const char* name;
    std::string text;
    int line;  // 0: the message has no position
    const char* needle;
  };
  const std::vector<Case> cases = {
      {"empty.yaml", "", 0, "empty"},
      {"nul.yaml", std::string("launch: {elevation_deg: 80.0}\n\0\x01\x02", 32), 0, "NUL bytes"},
      {"not_yaml.yaml", "launch: [\n  {", 2, "not valid YAML"},
      {"scalar.yaml", "42\n", 1, "must be a map"},
      {"list.yaml", "- 1\n- 2\n", 1, "must be a map"},
      {"unknown_key.yaml", base + "instrument: {}\n", 4, "did you mean 'instruments'"},
      {"missing_key.yaml", "stages: []\n", 1, "missing required key 'launch'"},
      {"string_for_number.yaml", base + "instruments: {accelerometer: {bias_g: [1e-4, x, 0]}}\n", 4, "must be a number, not 'x'"},
      {"map_for_list.yaml", base + "attitude_program: {from_s: 0, to_s: 10}\n", 4, "must be a list"},
      {"two_axes.yaml", base + "instruments: {gyro: {drift_deg_h: [0.1, 0.1]}}\n", 4, "not 2"},
      {"four_axes.yaml", base + "instruments: {gyro: {drift_deg_h: [0.1, 0.1, 0.1, 0.1]}}\n", 4, "not 4"},
      {"nan.yaml", base + "instruments: {gyro: {drift_deg_h: [.nan, 0, 0]}}\n", 4, "must be finite, not '.nan'"},
      {"inf.yaml", with_stage("total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: .inf, isp_s: 300.0, burn_s: 60.0"), 3, "must be finite"},
      {"huge.yaml", with_stage("total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 1e308, isp_s: 300.0, burn_s: 60.0"), 3, "beyond the supported range"},
      {"negative_mass.yaml", with_stage("total_mass_t: -10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 60.0"), 3, "must be positive, not -10"},
      {"zero_mass.yaml", with_stage("total_mass_t: 10.0, burnout_mass_t: 0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 60.0"), 3, "burnout_mass_t' must be positive"},
      {"zero_burn.yaml", with_stage("total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 0"), 3, "burn_s' must be positive"},
      {"zero_step.yaml", base + "integration: {step_s: 0}\n", 4, "step_s' must be positive"},
      {"burnout.yaml", with_stage("total_mass_t: 10.0, burnout_mass_t: 12.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 60.0"), 3, "must be less than total_mass_t"},
      {"cannot_lift.yaml", with_stage("total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 9.0, isp_s: 300.0, burn_s: 60.0"), 3, "thrust-to-weight"},
      {"overlap.yaml", base + "attitude_program:\n  - {from_s: 0, to_s: 30}\n  - {from_s: 20, to_s: 40}\n", 6, "overlaps"},
      {"backwards.yaml", base + "attitude_program:\n  - {from_s: 30, to_s: 20}\n", 5, "must be later than from_s"},
      {"past_end.yaml", base + "attitude_program:\n  - {from_s: 30, to_s: 90}\n", 5, "extends past injection at 60 s"},
      // Events need not fall on the step grid (docs/config.md); two that are
      // closer than 1e-9 s without being the same event are an error.
      {"close_events.yaml", base + "attitude_program:\n  - {from_s: 0, to_s: 59.9999999995}\n", 3, "closer than 1e-09 s"},
      {"too_many_steps.yaml", with_stage("total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 600000.0") + "integration: {step_s: 0.001}\n",
       3, "RK4 steps"},
      {"integrator.yaml", base + "integration: {method: euler}\n", 4, "unknown integration.method 'euler'"},
      {"deep.yaml", base + "title: " + std::string(1000, '[') + std::string(1000, ']') + "\n", 4, "nested deeper than"},
      {"alias_bomb.yaml", bomb, 4, "unknown key 'a0'"},  // refused before any alias is followed
      // A datasheet's terms (docs/model.md section 4).
      {"not_3x3.yaml", base + "instruments: {gyro: {misalignment_mrad: [[0, 1, 0], [0, 0, 0]]}}\n", 4, "3x3 list of lists"},
      {"diagonal.yaml", base + "instruments: {accelerometer: {misalignment_rad: [[1e-3, 0, 0], [0, 0, 0], [0, 0, 0]]}}\n", 4,
       "on the diagonal, which must be 0"},
      {"markov_no_tau.yaml", base + "instruments: {gyro: {bias_instability_deg_h: [1, 1, 1]}}\n", 4, "needs 'instruments.gyro.bias_correlation_s'"},
      {"tau_no_markov.yaml", base + "instruments: {gyro: {bias_correlation_s: [1, 1, 1]}}\n", 4, "which is not given"},
      {"negative_psd.yaml", base + "instruments: {accelerometer: {vrw_m_s_rt_h: [0.01, -0.01, 0]}}\n", 4, "must be non-negative"},
      {"zero_tau.yaml", base + "instruments: {accelerometer: {bias_instability_ug: [5, 5, 5], bias_correlation_s: [0, 1, 1]}}\n", 4,
       "bias_correlation_s[0]' must be positive"},
      {"two_units.yaml", base + "instruments: {accelerometer: {vrw_m_s_rt_h: [0.01, 0, 0], vrw_ug_rt_hz: [5, 0, 0]}}\n", 4,
       "in two units"},
  };
  const fs::path out = scratch() / "keep.csv";
  for (const Case& c : cases) {
    INFO(c.name);
    std::ofstream(out, std::ios::binary) << "precious\n";
    const fs::path cfg = write_config(c.name, c.text);
    const Run r = run("-o '" + out.string() + "' '" + cfg.string() + "'");
    INFO("stderr: " << r.err);
    CHECK(r.status == 3);
    CHECK(r.out.empty());
    const std::string where = "strapdown_budget: " + cfg.string() + (c.line ? ":" + std::to_string(c.line) + ":" : ": ");
    CHECK(r.err.rfind(where, 0) == 0);
    CHECK(r.err.find(c.needle) != std::string::npos);
    CHECK(slurp(out) == "precious\n");
    CHECK(run("'" + cfg.string() + "'").out.empty());
  }

  // Files that are not there, not files, or too large to be a config.
  const fs::path big = write_config("big.yaml", base + "# " + std::string(2u << 20, 'x') + "\n");
  for (const auto& [path, needle] : std::vector<std::pair<fs::path, std::string>>{
           {scratch() / "absent.yaml", "no such file"}, {scratch(), "is a directory"}, {big, "larger than"},
           {fs::path("/dev/null"), "is not a regular file"}}) {
    INFO(path);
    const Run r = run("-o '" + out.string() + "' '" + path.string() + "'");
    CHECK(r.status == 3);
    CHECK(r.out.empty());
    CHECK(r.err.rfind("strapdown_budget: " + path.string() + ": ", 0) == 0);
    CHECK(r.err.find(needle) != std::string::npos);
    CHECK(slurp(out) == "precious\n");
  }
}

TEST_CASE("the --check flag validates without integrating", "[cli]") {
  const Run ok = run("--check '" + nominal + "'");
  CHECK(ok.status == 0);
  CHECK(ok.out == nominal + ": ok: 4 stages, 13 events, 10 rate segments, 17 sources, rk4 0.01 s (81000 steps), injection at 810 s\n");
  const fs::path bad = write_config("check_bad.yaml", "launch: {elevation_deg: 80.0}\nstages: 3\n");
  const Run r = run("--check '" + bad.string() + "'");
  CHECK(r.status == 3);
  CHECK(r.out.empty());
  CHECK(r.err.find(bad.string() + ":2:") != std::string::npos);
}

TEST_CASE("a trajectory that goes underground is a numerical failure, exit 4", "[cli]") {
  // Thrust-to-weight 1.5 at 20 deg: the vertical thrust 0.51 g cannot hold
  // the vehicle up, so it goes below the surface at once.
  const fs::path cfg = write_config(
      "underground.yaml",
      "launch: {elevation_deg: 20.0}\nstages:\n  - {total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 15.0, isp_s: 150.0, burn_s: 60.0}\n");
  const fs::path out = scratch() / "keep4.csv";
  std::ofstream(out, std::ios::binary) << "precious\n";
  const Run r = run("-o '" + out.string() + "' '" + cfg.string() + "'");
  CHECK(r.status == 4);
  CHECK(r.out.empty());
  CHECK(r.err.rfind("strapdown_budget: " + cfg.string() + ": ", 0) == 0);
  CHECK(r.err.find("below the Earth's surface at t = ") != std::string::npos);
  CHECK(slurp(out) == "precious\n");
}

TEST_CASE("an imported trajectory through the Earth is a numerical failure too, exit 4 with the time", "[cli]") {
  // A file in the wrong units or frame can pass through the
  // Earth; its interpolated radius is checked like the built-in vehicle's.
  // Falling straight down at 100 m/s from 1 km, f given (no threshold):
  // the surface is crossed at t = 10 s, inside the first 0.01 s step after it.
  const std::string header = strapdown::io::trajectory_header;
  std::string csv = header + "\n";
  for (int t = 0; t <= 20; t += 2) {
    const double z = 6378137.0 + 1000.0 - 100.0 * t;
    csv += std::to_string(t) + ",0,0," + strapdown::io::format_number(z) + ",0,0,-100,1,0,0,0,0,0,0,0,0,0\n";
  }
  write_config("through.csv", csv);
  const fs::path cfg = write_config("through.yaml", "trajectory: {file: through.csv}\n"
                                                    "instruments: {accelerometer: {bias_g: [1e-4, 1e-4, 1e-4]}}\n");
  const Run r = run("--frame inertial '" + cfg.string() + "'");
  CHECK(r.status == 4);
  CHECK(r.out.empty());
  INFO(r.err);
  CHECK(r.err.find("below the Earth's surface at t = 10.0") != std::string::npos);
}

TEST_CASE("the output file gets the mode the umask gives, as any program's does", "[cli]") {
  // mkstemp's 0600 must not survive the rename: 0666 & ~022 = 0644.
  const fs::path out = scratch() / "mode.csv";
  fs::remove(out);
  const std::string cmd = "umask 022; '" + std::string(STRAPDOWN_BUDGET_EXE) + "' --table injection -o '" +
                          out.string() + "' '" + nominal + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK((fs::status(out).permissions() & fs::perms::all) ==
        (fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read));
}

TEST_CASE("a text cell with a comma or a quote is quoted as RFC 4180 says", "[cli]") {
  const fs::path cfg = write_config(
      "comma.yaml",
      "launch: {elevation_deg: 80.0}\nstages:\n"
      "  - {name: \"1,a\", total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 60.0}\n"
      "  - {name: 'say \"b\"', total_mass_t: 3.0, burnout_mass_t: 1.0, thrust_tf: 10.0, isp_s: 300.0, burn_s: 60.0}\n"
      "instruments: {accelerometer: {bias_g: [1e-4, 0, 0]}}\n");
  const Run r = run("--table phases '" + cfg.string() + "'");
  REQUIRE(r.status == 0);
  const std::vector<std::string> rows = lines(r.out);
  REQUIRE(rows.size() == 3);
  CHECK(rows[1].rfind("accelerometer,bias,\"1,a burn\",1e-04,0,0,g,", 0) == 0);
  CHECK(rows[2].rfind("accelerometer,bias,\"say \"\"b\"\" burn\",1e-04,0,0,g,", 0) == 0);
  // Every row still has the header's 18 cells once quoted commas are skipped.
  for (const std::string& row : rows) {
    std::size_t cells = 1;
    bool quoted = false;
    for (char ch : row) {
      if (ch == '"') quoted = !quoted;
      else if (ch == ',' && !quoted) ++cells;
    }
    CHECK(cells == 18);
  }
}

TEST_CASE("a trajectory exported with --table trajectory flies back to the same budget", "[cli]") {
  // The round trip through files: samples every 1 s, flown back,
  // give the built-in budget to 1e-4 per entry (cells near zero against
  // their column's largest, as in test_sampled).
  const fs::path csv = scratch() / "memo_1s.csv";
  REQUIRE(run("--table trajectory --every 1 -o '" + csv.string() + "' '" + nominal + "'").status == 0);
  const fs::path cfg = write_config("imported.yaml",
                                    "trajectory: {file: memo_1s.csv}\n"
                                    "instruments:\n  gyro: {drift_deg_h: [0.1, 0.1, 0.1]}\n"
                                    "  accelerometer: {bias_g: [1e-4, 1e-4, 1e-4], scale_factor: [5e-4, 5e-4, 5e-4]}\n");
  const Run check = run("--check '" + cfg.string() + "'");
  CHECK(check.status == 0);
  CHECK(check.out.find("822 samples, 0 to 810 s, 13 events, point_mass gravity, 9 sources") != std::string::npos);
  CHECK(check.out.find("largest |dV/dt - (C f + g)| ") != std::string::npos);
  const Run imported = run("'" + cfg.string() + "'");
  REQUIRE(imported.status == 0);
  const Run builtin = run("'" + nominal + "'");
  const std::vector<std::string> a = lines(imported.out), b = lines(builtin.out);
  REQUIRE(a.size() == b.size());
  CHECK(a[0] == b[0]);
  // The rows of the coefficients both configure: e0, bias, accelerometer scale factor.
  for (std::size_t i : {1, 5, 7}) {
    const std::vector<std::string> x = cells(a[i]), y = cells(b[i]);
    CHECK(x[1] == y[1]);
    double scale = 0;
    for (std::size_t k = 6; k < 12; ++k) scale = std::max(scale, std::abs(std::stod(y[k])));
    for (std::size_t k = 6; k < 12; ++k) {
      INFO(a[i] << " / " << b[i] << " cell " << k);
      CHECK(std::abs(std::stod(x[k]) - std::stod(y[k])) <= 1e-4 * std::max(std::abs(std::stod(y[k])), 1e-6 * scale));
    }
  }
  // The injection table of an imported trajectory has no mass row.
  const Run inj = run("--table injection '" + cfg.string() + "'");
  CHECK(inj.status == 0);
  CHECK(inj.out.find("final_mass_t") == std::string::npos);
  CHECK(inj.out.find("altitude_km,") != std::string::npos);
}

TEST_CASE("every class of bad trajectory input: exit 3, FILE:LINE:COL, no output, -o untouched", "[cli]") {
  const std::string header = strapdown::io::trajectory_header;
  const std::string row0 = "0,0,0,6378137,0,0,0,1,0,0,0,0,0,9.8,0,0,0";
  const std::string row1 = "1,0,0,6378137,0,0,0,1,0,0,0,0,0,9.8,0,0,0";
  struct Case {
    const char* name;
    std::string csv;
    int line;
    int column;
    const char* needle;
  };
  const std::vector<Case> cases = {
      {"header.csv", "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,fx,fy_m_s2,fz_m_s2,wx_rad_s,wy_rad_s,wz_rad_s\n" + row0 + "\n" + row1 + "\n",
       1, 50, "header column 12 is 'fx', expected 'fx_m_s2'"},
      {"short_header.csv", "t_s,x_m,y_m\n", 1, 12, "the header ends after column 3"},
      {"cell.csv", header + "\n" + row0 + "\n1,0,0,6378137,zero,0,0,1,0,0,0,0,0,9.8,0,0,0\n", 3, 15, "'vx_m_s' must be a number, not 'zero'"},
      {"norm.csv", header + "\n" + row0 + "\n1,0,0,6378137,0,0,0,1.01,0,0,0,0,0,9.8,0,0,0\n", 3, 21, "quaternion's norm"},
      {"backwards.csv", header + "\n" + row1 + "\n" + row0 + "\n", 3, 1, "time goes backwards"},
      {"one_sample.csv", header + "\n" + row0 + "\n", 2, 1, "at least two samples"},
      {"nonfinite.csv", header + "\n" + row0 + "\n1,0,0,inf,0,0,0,1,0,0,0,0,0,9.8,0,0,0\n", 3, 7, "'z_m' must be a finite number"},
      {"cells.csv", header + "\n" + row0 + "\n1,0,0\n", 3, 1, "the row has 3 cells"},
  };
  const fs::path out = scratch() / "keep_traj.csv";
  for (const Case& c : cases) {
    INFO(c.name);
    const fs::path csv = write_config(c.name, c.csv);
    const fs::path cfg = write_config(std::string(c.name) + ".yaml", "trajectory: {file: " + std::string(c.name) + "}\n");
    std::ofstream(out, std::ios::binary) << "precious\n";
    const Run r = run("-o '" + out.string() + "' '" + cfg.string() + "'");
    INFO("stderr: " << r.err);
    CHECK(r.status == 3);
    CHECK(r.out.empty());
    CHECK(r.err.rfind("strapdown_budget: " + csv.string() + ":" + std::to_string(c.line) + ":" + std::to_string(c.column) + ": ", 0) == 0);
    CHECK(r.err.find(c.needle) != std::string::npos);
    CHECK(slurp(out) == "precious\n");
  }
  // The vehicle's sections beside a trajectory; an unknown gravity model;
  // an injection time outside the samples; a missing file; one over the size limit.
  write_config("good_traj.csv", header + "\n" + row0 + "\n" + row1 + "\n");
  // A file one byte over the stated limit (sparse: no disk is written).
  const fs::path huge = write_config("huge.csv", header + "\n");
  fs::resize_file(huge, strapdown::io::max_trajectory_bytes + 1);
  for (const auto& [yaml, line, needle] : std::vector<std::tuple<std::string, int, std::string>>{
           {"trajectory: {file: huge.csv}\n", 0, "larger than 268435456 bytes, the limit for a trajectory file"},
           {"trajectory: {file: good_traj.csv}\nlaunch: {elevation_deg: 80}\n", 2, "must not have it"},
           {"trajectory: {file: good_traj.csv, gravity: j4}\n", 1, "unknown trajectory.gravity 'j4'"},
           {"trajectory: {file: good_traj.csv, end_s: 5}\n", 1, "outside the samples' span"},
           {"trajectory: {file: absent.csv}\n", 0, "no such file"}}) {
    INFO(yaml);
    const fs::path cfg = write_config("traj_cfg.yaml", yaml);
    const Run r = run("'" + cfg.string() + "'");
    INFO("stderr: " << r.err);
    CHECK(r.status == 3);
    CHECK(r.out.empty());
    CHECK(r.err.find(needle) != std::string::npos);
    if (line > 0) CHECK(r.err.rfind("strapdown_budget: " + cfg.string() + ":" + std::to_string(line) + ":", 0) == 0);
  }
}

TEST_CASE("a trajectory from a CCSDS OEM and AEM runs, and their bad input is refused with FILE:LINE:COL", "[cli]") {
  // The memo's nominal every 0.1 s written as an OEM and an AEM by the
  // library's writers, flown back: all,total within 1e-3 of the built-in
  // (f and w derived: the bar for derived outputs, docs/config.md). Every 1 s its
  // derived force is refused (2.7e-3 m/s^2 at the last burn's end against
  // the default threshold 1e-5: test_ephemeris has the study).
  namespace io = strapdown::io;
  const io::Config& nom = test::nominal_config();
  const std::vector<strapdown::TrajectorySampled> s = strapdown::sample_trajectory(nom.mission(), nom.integration.step_s, 0.1);
  const io::Epoch t0 = *io::parse_epoch("2026-12-14T09:30:00");
  const std::string oem = io::ccsds_oem(s, t0), aem = io::ccsds_aem(s, t0);
  write_config("memo.oem", oem);
  write_config("memo.aem", aem);
  const fs::path cfg = write_config("ccsds.yaml", "trajectory: {oem: memo.oem, aem: memo.aem}\n"
                                                  "instruments: {accelerometer: {bias_g: [1e-4, 1e-4, 1e-4]}}\n");
  const Run check = run("--check '" + cfg.string() + "'");
  INFO(check.err);
  CHECK(check.status == 0);
  CHECK(check.out.find("memo.oem with " + (scratch() / "memo.aem").string() + ", " + std::to_string(s.size()) +
                       " samples, 0 to 810 s, 13 events, f and w derived") != std::string::npos);
  CHECK(check.out.find("samples up to 0.1") != std::string::npos);  // the leave-one-out estimates are printed
  CHECK(check.out.find("(force threshold 1e-05 m/s^2)") != std::string::npos);
  const Run a = run("--table budget '" + cfg.string() + "'");
  REQUIRE(a.status == 0);
  const fs::path builtin_cfg = write_config("builtin_bias.yaml", slurp(nominal).substr(0, slurp(nominal).find("instruments:")) +
                                                                     "instruments: {accelerometer: {bias_g: [1e-4, 1e-4, 1e-4]}}\n");
  const Run b = run("--table budget '" + builtin_cfg.string() + "'");
  REQUIRE(b.status == 0);
  const std::vector<std::string> x = cells(lines(a.out).back()), y = cells(lines(b.out).back());
  REQUIRE(x[0] == "all");
  for (std::size_t k = 6; k < 12; ++k) {
    INFO(lines(a.out).back() << " / " << lines(b.out).back() << " cell " << k);
    CHECK(std::abs(std::stod(x[k]) - std::stod(y[k])) <= 1e-3 * std::abs(std::stod(y[k])));
  }

  // Each class of bad OEM/AEM input: exit 3, the file, line and column,
  // nothing written, -o untouched.
  auto edit = [](std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    return text.replace(at, from.size(), to);
  };
  auto line_of = [](const std::string& text, const std::string& what) {
    return int(std::count(text.begin(), text.begin() + long(text.find(what)), '\n')) + 1;
  };
  struct Case {
    const char* what;
    std::string oem, aem;
    std::string file;  // "oem" or "aem": where the error is
    int line, column;
    const char* needle;
  };
  const std::string third = "2026-12-14T09:30:02.000000";
  const std::vector<Case> cases = {
      {"missing key", edit(oem, "CENTER_NAME = EARTH\n", ""), aem, "oem", line_of(oem, "META_START"), 1,
       "the metadata has no 'CENTER_NAME' (required)"},
      {"unsupported centre", edit(oem, "CENTER_NAME = EARTH", "CENTER_NAME = MARS"), aem, "oem",
       line_of(oem, "CENTER_NAME"), 15, "unsupported CENTER_NAME 'MARS' (supported: EARTH, in any case)"},
      {"unsupported frame", edit(oem, "REF_FRAME = EME2000", "REF_FRAME = ITRF"), aem, "oem", line_of(oem, "REF_FRAME"),
       13, "unsupported REF_FRAME 'ITRF': an Earth-fixed (rotating) frame (supported: EME2000 (or J2000), ICRF, GCRF"},
      {"unknown key", edit(oem, "META_STOP", "SPIN = 1\nMETA_STOP"), aem, "oem", line_of(oem, "META_STOP"), 1,
       "unsupported metadata key 'SPIN'"},
      {"attitude type", oem, edit(aem, "ATTITUDE_TYPE = QUATERNION", "ATTITUDE_TYPE = SPIN/NUTATION"), "aem", line_of(aem, "ATTITUDE_TYPE"), 17, "unsupported ATTITUDE_TYPE 'SPIN/NUTATION' (a nutating spin is not read)"},
      {"not a number", edit(oem, third + " ", third + " x"), aem, "oem", line_of(oem, third), 28,
       "X must be a number"},
      {"quaternion norm", oem, edit(aem, aem.substr(aem.find(third), aem.find('\n', aem.find(third)) - aem.find(third)),
                                    third + " 1.1 0 0 0"), "aem", line_of(aem, third), 28,
       "quaternion's norm"},
      {"time backwards", edit(oem, third, "2026-12-14T09:30:00.500000"), aem, "oem", line_of(oem, third), 1,
       "time goes backwards"},
      {"spans differ", oem, aem.substr(0, aem.rfind("2026-12-14T09:43:30")) + "DATA_STOP\n",
       "aem", 0, 0, "must cover the same span"},
  };
  const fs::path out = scratch() / "keep_ccsds.csv";
  for (const Case& c : cases) {
    INFO(c.what);
    write_config("bad.oem", c.oem);
    write_config("bad.aem", c.aem);
    const fs::path bad = write_config("bad_ccsds.yaml", "trajectory: {oem: bad.oem, aem: bad.aem}\n");
    std::ofstream(out, std::ios::binary) << "precious\n";
    const Run r = run("-o '" + out.string() + "' '" + bad.string() + "'");
    INFO("stderr: " << r.err);
    CHECK(r.status == 3);
    CHECK(r.out.empty());
    const std::string where = (scratch() / ("bad." + c.file)).string() + ":";
    if (c.line > 0)
      CHECK(r.err.rfind("strapdown_budget: " + where + std::to_string(c.line) + ":" + std::to_string(c.column) + ": ", 0) == 0);
    else
      CHECK(r.err.rfind("strapdown_budget: " + where, 0) == 0);
    CHECK(r.err.find(c.needle) != std::string::npos);
    CHECK(slurp(out) == "precious\n");
  }
  // The config's side: a CSV and ephemerides together, one without the other.
  for (const auto& [yaml, needle] : std::vector<std::pair<std::string, std::string>>{
           {"trajectory: {file: memo.csv, oem: memo.oem, aem: memo.aem}\n", "either 'file'"},
           {"trajectory: {oem: memo.oem}\n", "'trajectory.oem' needs 'trajectory.attitude': an attitude file (AEM, STK .a), 'velocity'"},
           {"trajectory: {ephemeris: memo.oem, oem: memo.oem, aem: memo.aem}\n", "'trajectory.oem' is another name of 'trajectory.ephemeris'; give one"},
           {"trajectory: {gravity: j2}\n", "needs 'file' (a trajectory CSV) or 'ephemeris' (a CCSDS OEM or an STK .e) and 'attitude'"}}) {
    INFO(yaml);
    const fs::path bad = write_config("bad_ccsds.yaml", yaml);
    const Run r = run("'" + bad.string() + "'");
    CHECK(r.status == 3);
    CHECK(r.err.rfind("strapdown_budget: " + bad.string() + ":1:", 0) == 0);
    CHECK(r.err.find(needle) != std::string::npos);
  }
}

TEST_CASE("the inertial frame (--frame inertial): inertial components instead of the local ones, no orbit columns", "[cli]") {
  const std::string comps = "dVx_m_s,dVy_m_s,dVz_m_s,dRx_km,dRy_km,dRz_km";
  struct Case {
    std::string table, header;
  };
  const std::vector<Case> cases = {
      {"budget", "group,coefficient,value_x,value_y,value_z,unit," + comps},
      {"sensitivity", "group,coefficient,value_x,value_y,value_z,unit," + comps},
      {"per-source", "group,coefficient,axis,unit," + comps},
      {"phases", "group,coefficient,phase,value_x,value_y,value_z,unit," + comps},
      {"history --every 90", "t_s,group,coefficient," + comps},
      {"monte-carlo --samples 2 --step 0.05", "group,coefficient,value_x,value_y,value_z,unit," + comps},
  };
  // Under the sanitizers at 0.05 s: the headers do not depend on the step,
  // and each comparison below is between runs at the same step.
  const std::string step = test::sanitized ? " --step 0.05" : "";
  for (const Case& c : cases) {
    INFO("--table " << c.table);
    const Run r = run("--frame inertial --table " + c.table + step + " '" + nominal + "'");
    REQUIRE(r.status == 0);
    const std::vector<std::string> ls = lines(r.out);
    CHECK(ls[0] == c.header);
    for (const std::string& row : ls) CHECK(std::count(row.begin(), row.end(), ',') == std::count(ls[0].begin(), ls[0].end(), ','));
  }
  // --frame local is the default.
  CHECK(run("--frame local --table phases" + step + " '" + nominal + "'").out ==
        run("--table phases" + step + " '" + nominal + "'").out);
  // The samples too; the all-instruments row has the local row's magnitudes.
  const fs::path samples = scratch() / "samples_inertial.csv";
  REQUIRE(run("--frame inertial --table monte-carlo --samples 2 --step 0.05 --samples-out '" + samples.string() + "' '" +
              nominal + "'").status == 0);
  CHECK(lines(slurp(samples))[0].rfind("# strapdown_samples ", 0) == 0);
  CHECK(lines(slurp(samples))[1] == "sample," + comps);
  const std::vector<std::string> a = cells(lines(run("--frame inertial" + step + " '" + nominal + "'").out).back());
  const std::vector<std::string> b = cells(lines(run(step + " '" + nominal + "'").out).back());
  auto norm = [](const std::vector<std::string>& x, std::size_t from) {
    return std::hypot(std::stod(x[from]), std::stod(x[from + 1]), std::stod(x[from + 2]));
  };
  CHECK(norm(a, 6) == Approx(norm(b, 6)).epsilon(1e-12));
  CHECK(norm(a, 9) == Approx(norm(b, 9)).epsilon(1e-12));
  // Not for tables without error columns; an unknown frame.
  for (const char* args : {"--frame inertial --table injection", "--frame inertial --table requirements",
                           "--frame inertial --table orbit", "--frame ecef"}) {
    INFO(args);
    const Run r = run(std::string(args) + " '" + nominal + "'");
    CHECK(r.status == 2);
    CHECK(r.out.empty());
  }
  // A final velocity along R: the local frame is undefined, and the error
  // says to use the inertial one (exit 3, nothing written).
  const std::string header = strapdown::io::trajectory_header;
  write_config("still.csv", header + "\n0,0,0,6378137,0,0,0,1,0,0,0,0,0,9.8,0,0,0\n10,0,0,6378137,0,0,0,1,0,0,0,0,0,9.8,0,0,0\n");
  const fs::path still = write_config("still.yaml", "trajectory: {file: still.csv}\n"
                                                    "instruments: {accelerometer: {bias_g: [1e-4, 0, 0]}}\n");
  const Run bad = run("'" + still.string() + "'");
  CHECK(bad.status == 3);
  CHECK(bad.out.empty());
  CHECK(bad.err.find("use --frame inertial") != std::string::npos);
  CHECK(bad.err.find("Frame::") == std::string::npos);  // the option's name, not the library's identifier
  const Run good = run("--frame inertial '" + still.string() + "'");
  CHECK(good.status == 0);
  CHECK(lines(good.out)[0] == "group,coefficient,value_x,value_y,value_z,unit," + comps);
}

TEST_CASE("docs/csv.md lists every error column as columns.hpp describes it", "[cli]") {
  // The one description of the columns (columns.hpp) and the document a
  // reader of the repository sees must agree, row for row.
  const std::string doc = slurp(test::source_path("docs/csv.md"));
  for (const strapdown::ColumnInfo& c : strapdown::columns()) {
    const std::string row = std::string("| ") + c.name + " | " + (c.inertial_name ? c.inertial_name : "-") + " | " +
                            c.unit + " | " + c.meaning + " |";
    INFO(row);
    CHECK(doc.find(row) != std::string::npos);
  }
}

TEST_CASE("instruments in a file of their own: read relative to the config, errors name that file", "[cli]") {
  write_config("imu_package.yaml", "gyro: {drift_deg_h: [0.1, 0.1, 0.1]}\naccelerometer: {bias_g: [1e-4, 1e-4, 1e-4]}\n");
  const std::string vehicle = slurp(nominal).substr(0, slurp(nominal).find("instruments:"));
  const fs::path cfg = write_config("with_imu.yaml", vehicle + "instruments: imu_package.yaml\n");
  const fs::path inline_cfg = write_config("inline_imu.yaml", vehicle +
                                                                  "instruments:\n  gyro: {drift_deg_h: [0.1, 0.1, 0.1]}\n"
                                                                  "  accelerometer: {bias_g: [1e-4, 1e-4, 1e-4]}\n");
  const Run a = run("'" + cfg.string() + "'"), b = run("'" + inline_cfg.string() + "'");
  INFO(a.err);
  REQUIRE(a.status == 0);
  CHECK(a.out == b.out);
  // A bad key inside the instruments file: that file, its line and column.
  const fs::path bad_imu = write_config("bad_imu.yaml", "gyro: {drift_deg_h: [0.1, 0.1, 0.1]}\naccelerometer: {bias_kg: [1, 1, 1]}\n");
  const fs::path bad = write_config("with_bad_imu.yaml", vehicle + "instruments: bad_imu.yaml\n");
  const Run r = run("'" + bad.string() + "'");
  CHECK(r.status == 3);
  CHECK(r.out.empty());
  CHECK(r.err.rfind("strapdown_budget: " + bad_imu.string() + ":2:", 0) == 0);
  CHECK(r.err.find("bias_kg") != std::string::npos);
  const fs::path missing = write_config("with_missing_imu.yaml", vehicle + "instruments: nowhere.yaml\n");
  const Run m = run("'" + missing.string() + "'");
  CHECK(m.status == 3);
  CHECK(m.err.find("nowhere.yaml: no such file") != std::string::npos);
}

TEST_CASE("the memo vehicle with each IMU preset: the covariance table and the budget agree", "[cli]") {
  // configs/memo_hg1700.yaml and memo_hg9900.yaml read configs/imu/*.yaml.
  // The covariance table's diagonal is the square of the all,total
  // components (both RSS every term, deterministic ones as 1 sigma).
  for (const char* name : {"configs/memo_hg1700.yaml", "configs/memo_hg9900.yaml"}) {
    INFO(name);
    const std::string cfg = "'" + test::source_path(name) + "'";
    const Run b = run(cfg), c = run("--table covariance " + cfg);
    INFO(b.err << c.err);
    REQUIRE(b.status == 0);
    REQUIRE(c.status == 0);
    const std::vector<std::string> rows = lines(b.out), cov = lines(c.out);
    REQUIRE(cov.size() == 7);
    const std::vector<std::string> all = cells(rows.back());
    REQUIRE(all[0] == "all");
    const double comp[6] = {std::stod(all[9]) * 1e3, std::stod(all[10]) * 1e3, std::stod(all[11]) * 1e3,
                            std::stod(all[6]), std::stod(all[7]), std::stod(all[8])};  // dR (km -> m), dV
    for (int i = 0; i < 6; ++i) {
      const std::vector<std::string> row = cells(cov[std::size_t(i) + 1]);
      CHECK(row[0] == cells(cov[0])[std::size_t(i) + 1]);
      CHECK(std::sqrt(std::stod(row[std::size_t(i) + 1])) == Approx(comp[i]).epsilon(1e-9));
      for (int j = 0; j < 6; ++j)
        CHECK(std::stod(row[std::size_t(j) + 1]) == Approx(std::stod(cells(cov[std::size_t(j) + 1])[std::size_t(i) + 1])).margin(1e-9));
    }
  }
  const Run check = run("--check '" + test::source_path("configs/memo_hg1700.yaml") + "'");
  CHECK(check.out.find(", 6 sources, 6 random terms, rk4") != std::string::npos);
  const Run r = run("--table requirements '" + test::source_path("configs/memo_hg1700.yaml") + "'");
  CHECK(r.status == 0);
  CHECK(r.out.find("gyro,arw,deg/sqrt(h),0.125,") != std::string::npos);
  CHECK(r.out.find("accelerometer,vrw,m/s/sqrt(h),0.019812,") != std::string::npos);
}

TEST_CASE("a launch site: the injection table gives the orbit's orientation, no node when equatorial", "[cli]") {
  const std::string vehicle = slurp(nominal).substr(slurp(nominal).find("integration:"));
  const fs::path cape = write_config("cape.yaml", "launch: {elevation_deg: 80.0, latitude_deg: 28.5, longitude_deg: -80.6, "
                                                  "azimuth_deg: 90, earth_rotation: true}\n" + vehicle);
  const fs::path equator = write_config("equator.yaml", "launch: {elevation_deg: 80.0, latitude_deg: 0, azimuth_deg: 90}\n" + vehicle);
  const Run a = run("--table injection '" + cape.string() + "'"), b = run("--table injection '" + equator.string() + "'");
  INFO(a.err << b.err);
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  const auto value = [](const std::string& table, const std::string& row) {
    for (const std::string& l : lines(table))
      if (l.rfind(row + ",", 0) == 0) return cells(l)[1];
    return std::string("missing");
  };
  CHECK(std::stod(value(a.out, "inclination_deg")) == Approx(28.5).epsilon(1e-6));
  CHECK(std::stod(value(a.out, "raan_deg")) >= 0);
  CHECK(value(b.out, "raan_deg").empty());
  CHECK(std::stod(value(b.out, "inclination_deg")) < 1e-6);
  // Without the Earth's rotation the budget is the memo's from any site.
  const Run site_budget = run("'" + equator.string() + "'"), memo_budget = run("'" + nominal + "'");
  const std::vector<std::string> x = lines(site_budget.out), y = lines(memo_budget.out);
  REQUIRE(x.size() == y.size());
  const std::vector<std::string> xt = cells(x.back()), yt = cells(y.back());
  for (std::size_t c = 6; c < xt.size(); ++c)
    CHECK(std::stod(xt[c]) == Approx(std::stod(yt[c])).epsilon(1e-9));
}

TEST_CASE("dispersion: open loop, a gyro's row is the budget's and an accelerometer's is zero", "[cli]") {
  // The memo's vehicle flies its program by its computed attitude: an
  // accelerometer error moves the computer only, a gyro's the truth only,
  // by minus the navigation error (docs/model.md section 9).
  const std::string step = test::sanitized ? " --step 0.05" : "";
  const Run d = run("--table dispersion" + step + " '" + nominal + "'");
  const Run b = run("--table budget" + step + " '" + nominal + "'");
  REQUIRE(d.status == 0);
  REQUIRE(b.status == 0);
  const std::vector<std::string> dl = lines(d.out), bl = lines(b.out);
  REQUIRE(dl.size() == bl.size());
  int gyro = 0, accelerometer = 0;
  for (std::size_t i = 1; i < dl.size(); ++i) {
    const std::vector<std::string> dc = cells(dl[i]), bc = cells(bl[i]);
    REQUIRE(dc.size() == bc.size() + 2);
    INFO(dl[i]);
    for (std::size_t j = 6; j < bc.size(); ++j) {
      if (dc[0] == "gyro" || dc[0] == "alignment") {
        CHECK(dc[j] == bc[j]);
      } else if (dc[0] == "accelerometer") {
        CHECK(std::stod(dc[j]) == 0.0);
      }
    }
    gyro += dc[0] == "gyro" && std::stod(dc[6]) > 0.0;
    accelerometer += dc[0] == "accelerometer" && std::stod(bc[6]) > 0.0;
    CHECK(dc[bc.size()] == "0");  // no cutoff to move
  }
  CHECK(gyro > 0);
  CHECK(accelerometer > 0);
}

TEST_CASE("guidance: --check flies the law and prints its margin, every table flies the guided nominal, exit 3 out of reach", "[cli]") {
  const std::string guided = test::source_path("configs/guided_two_stage.yaml");
  const Run c = run("--check '" + guided + "'");
  REQUIRE(c.status == 0);
  CHECK(c.out.find("guidance of stage 2: cutoff at 465.0") != std::string::npos);
  CHECK(c.out.find("propellant margin 10.9") != std::string::npos);
  // The injection table: the target's 200 km circular (the config's), to
  // the guidance's bars (1 m, 1 mm/s: docs/model.md section 9).
  const Run inj = run("--table injection '" + guided + "'");
  REQUIRE(inj.status == 0);
  const auto value = [&](const std::string& key) {
    const std::size_t at = inj.out.find("\n" + key + ",");
    REQUIRE(at != std::string::npos);
    return std::stod(inj.out.substr(at + key.size() + 2));
  };
  CHECK(std::abs(value("altitude_km") - 200.0) < 1e-3);
  CHECK(std::abs(value("vertical_velocity_m_s")) < 1e-3);
  CHECK(value("time_s") < 466.0);
  // Out of reach: exit 3 at guidance.target, nothing written.
  std::string text = slurp(guided);
  text.replace(text.find("altitude_km: 200.0"), 18, "altitude_km: 5000.0");
  const Run far = run("'" + write_config("guided_far.yaml", text).string() + "'");
  CHECK(far.status == 3);
  CHECK(far.out.empty());
  CHECK(far.err.find("guided_far.yaml:13:") != std::string::npos);
  CHECK(far.err.find("guidance:") != std::string::npos);
}

TEST_CASE("dispersion: the vehicle's rows and their total in all,total", "[cli]") {
  // configs/guided_two_stage.yaml's six vehicle dispersions: one row each
  // (group vehicle, <stage>.<key>, its 1 sigma in value_x and its unit),
  // after the instruments' rows; vehicle,total their RSS, and all,total
  // the RSS of the group totals (the budget's rule, docs/csv.md).
  const std::string guided = test::source_path("configs/guided_two_stage.yaml");
  const std::string step = test::sanitized ? " --step 0.05" : "";
  const Run d = run("--table dispersion" + step + " '" + guided + "'");
  REQUIRE(d.status == 0);
  std::vector<std::vector<std::string>> vehicle;
  std::map<std::string, std::vector<std::string>> total;
  for (const std::string& l : lines(d.out)) {
    const std::vector<std::string> c = cells(l);
    if (c[1] == "total") total[c[0]] = c;
    else if (c[0] == "vehicle") vehicle.push_back(c);
  }
  REQUIRE(vehicle.size() == 6);
  CHECK(vehicle[0][1] == "1.thrust_pct");
  CHECK(vehicle[0][2] == "1");
  CHECK(vehicle[0][3].empty());
  CHECK(vehicle[0][5] == "%");
  CHECK(vehicle[4][1] == "2.pitch_misalignment_deg");
  CHECK(vehicle[4][2] == "0.1");
  CHECK(vehicle[4][5] == "deg");
  REQUIRE(total.count("vehicle"));
  for (std::size_t j = 6; j < total["all"].size(); ++j) {
    double rows = 0.0, groups = 0.0;
    for (const auto& v : vehicle) rows += std::pow(std::stod(v[j]), 2);
    for (const char* g : {"gyro", "accelerometer", "alignment", "vehicle"}) groups += std::pow(std::stod(total[g][j]), 2);
    INFO("column " << j);
    CHECK(std::stod(total["vehicle"][j]) == Approx(std::sqrt(rows)).epsilon(1e-12));
    CHECK(std::stod(total["all"][j]) == Approx(std::sqrt(groups)).epsilon(1e-12));
  }
  CHECK(std::stod(total["vehicle"][18]) > 10.0);  // dprop_kg: the propellant a 1-sigma vehicle needs (34 kg)
}

TEST_CASE("history with guidance: the true dispersion, its interval on the transition pass's nodes", "[cli]") {
  const std::string guided = test::source_path("configs/guided_two_stage.yaml");
  const std::string step = test::sanitized ? " --step 0.05" : "";
  const Run h = run("--table history" + step + " '" + guided + "'");
  REQUIRE(h.status == 0);
  CHECK(lines(h.out).front() == strapdown::io::history_header(strapdown::Frame::local));
  const Run bad = run("--table history --every 0.01 --step 0.01 '" + guided + "'");
  CHECK(bad.status == 2);  // the option's fault (OptionError), as any --every off its grid
  CHECK(bad.out.empty());
  CHECK(bad.err.find("--every: with guidance, the history interval (on the transition pass's nodes, 0.05 s apart)") !=
        std::string::npos);
}

TEST_CASE("validation with guidance: the instruments' and the vehicle's rows, the flights short of cutoff noted",
          "[cli]") {
  const std::string guided = test::source_path("configs/guided_two_stage.yaml");
  const Run r = run("--table validation --step 0.05 '" + guided + "'");
  REQUIRE(r.status == 0);
  const std::vector<std::string> ls = lines(r.out);
  REQUIRE(ls.size() == 1 + (13 + 6) * 4);  // 13 instrument sources and 6 vehicle terms at 1, 10, 100, 1000 x
  CHECK(ls[0] == strapdown::io::validation_header);
  CHECK(ls[13 * 4 + 1].rfind("vehicle,1.thrust_pct,,1,1,", 0) == 0);
  std::size_t nan = 0;
  for (const std::string& l : ls) nan += l.size() > 3 && l.substr(l.size() - 3) == "nan";
  CHECK(nan > 0);  // a stage at 100 sigma of thrust does not fly the law to cutoff
  CHECK(r.err.find(std::to_string(nan) + " guided validation flights did not reach cutoff") != std::string::npos);
}

TEST_CASE("requirements with guidance: on the true dispersion by default, on the navigation error when asked",
          "[cli]") {
  // The allocations themselves are checked in tests/test_guidance.cpp; here
  // the key's contract: the default basis of a guided config, `on`, and the
  // refusals at the section (exit 3, nothing on stdout).
  const std::string guided = slurp(test::source_path("configs/guided_two_stage.yaml"));
  const std::string step = test::sanitized ? " --step 0.05" : "";
  const auto table = [&](const std::string& name, const std::string& requirements) {
    return run("--table requirements" + step + " '" + write_config(name, guided + requirements).string() + "'");
  };
  const Run by_default = table("req_guided.yaml", "requirements: {dVh_m_s: 3.0, dRv_km: 0.8, dRh_km: 14.0}\n");
  const Run truth = table("req_true.yaml", "requirements: {on: dispersion, dVh_m_s: 3.0, dRv_km: 0.8, dRh_km: 14.0}\n");
  const Run nav = table("req_nav.yaml", "requirements: {on: navigation, dVh_m_s: 3.0, dRv_km: 0.8, dRh_km: 14.0}\n");
  REQUIRE(by_default.status == 0);
  REQUIRE(nav.status == 0);
  CHECK(lines(by_default.out).size() == 1 + 5 + 1);
  CHECK(truth.out == by_default.out);
  CHECK(nav.out != by_default.out);
  // spec_scale from the other tables' totals: on the navigation error
  // min_c T_c / budget(all,total)_c; on the true dispersion the vehicle's
  // share comes off each tolerance in variance, sqrt(T^2 - V^2) / I with
  // V the dispersion's vehicle,total and I the RSS of its gyro,
  // accelerometer and alignment totals.
  const auto totals = [&](const std::string& t) {
    std::map<std::string, std::vector<double>> out;
    for (const std::string& l : lines(run("--table " + t + step + " '" + test::source_path("configs/guided_two_stage.yaml") + "'").out)) {
      const std::vector<std::string> c = cells(l);
      if (c.size() > 6 && c[1] == "total")
        for (std::size_t j = 6; j < c.size(); ++j) out[c[0]].push_back(std::stod(c[j]));
    }
    return out;
  };
  const std::vector<std::pair<std::size_t, double>> tol{{1, 3.0}, {3, 0.8}, {4, 14.0}};  // budget column, T
  auto budget = totals("budget"), dispersion = totals("dispersion");
  double nav_scale = INFINITY, true_scale = INFINITY;
  for (const auto& [j, t] : tol) {
    nav_scale = std::min(nav_scale, t / budget["all"][j]);
    double inst = 0.0;
    for (const char* g : {"gyro", "accelerometer", "alignment"}) inst += std::pow(dispersion[g][j], 2);
    true_scale = std::min(true_scale, std::sqrt(t * t - std::pow(dispersion["vehicle"][j], 2)) / std::sqrt(inst));
  }
  const auto spec_scale = [](const Run& r) { return std::stod(cells(lines(r.out).back())[5]); };
  CHECK(spec_scale(nav) == Approx(nav_scale).epsilon(1e-9));
  CHECK(spec_scale(by_default) == Approx(true_scale).epsilon(1e-9));
  const Run unknown = table("req_on.yaml", "requirements: {on: truth, dVh_m_s: 3.0}\n");
  CHECK(unknown.status == 3);
  CHECK(unknown.out.empty());
  CHECK(unknown.err.find("requirements.on 'truth' (valid: dispersion") != std::string::npos);
  const Run vehicle = table("req_vehicle.yaml", "requirements: {dVh_m_s: 3.0, dRh_km: 10.0}\n");
  CHECK(vehicle.status == 3);
  CHECK(vehicle.out.empty());
  CHECK(vehicle.err.find("req_vehicle.yaml:") != std::string::npos);
  CHECK(vehicle.err.find("the vehicle's dispersions alone give dRh_km 13.4") != std::string::npos);
}

TEST_CASE("monte-carlo with guidance: the guided vehicle's true and navigation rows, the samples out of propellant "
          "on stderr",
          "[cli]") {
  // The table's contract (the statistics against the linear analysis are
  // tests/test_guidance.cpp's): true,rms/linear/ratio then
  // navigation,rms/linear/ratio in the budget's columns and dtc_s; each
  // ratio row the rms over the linear, column by column; linear the
  // dispersion's and the budget's all,total rows.
  const std::string guided = test::source_path("configs/guided_two_stage.yaml");
  const std::string args = " --step 0.05 '" + guided + "'";
  const Run mc = run("--table monte-carlo --samples 8 --threads 2" + args);
  REQUIRE(mc.status == 0);
  CHECK_THAT(mc.err, Catch::Contains("guided Monte Carlo: 0 of 8 samples ran out of propellant"));
  CHECK(mc.err.find("does not yet draw") == std::string::npos);
  const std::vector<std::string> ls = lines(mc.out);
  REQUIRE(ls.size() == 7);
  CHECK(ls[0] == strapdown::io::budget_header() + ",dtc_s");
  const char* names[] = {"true,rms", "true,linear", "true,ratio", "navigation,rms", "navigation,linear",
                         "navigation,ratio"};
  for (int i = 0; i < 6; ++i) CHECK(ls[i + 1].rfind(std::string(names[i]) + ",", 0) == 0);
  const Run disp = run("--table dispersion" + args), budget = run(args);
  REQUIRE(disp.status == 0);
  REQUIRE(budget.status == 0);
  const std::vector<std::string> dl = cells(lines(disp.out).back()), bl = cells(lines(budget.out).back());
  const std::vector<std::string> tr = cells(ls[1]), tl = cells(ls[2]), tq = cells(ls[3]);
  const std::vector<std::string> nr = cells(ls[4]), nl = cells(ls[5]), nq = cells(ls[6]);
  for (std::size_t j = 6; j + 1 < tr.size(); ++j) {
    INFO("column " << j);
    CHECK(tl[j] == dl[j]);
    CHECK(nl[j] == bl[j]);
    CHECK(std::stod(tq[j]) == Approx(std::stod(tr[j]) / std::stod(tl[j])).epsilon(1e-12));
    CHECK(std::stod(nq[j]) == Approx(std::stod(nr[j]) / std::stod(nl[j])).epsilon(1e-12));
  }
  CHECK(tl.back() == dl[17]);  // the dispersion's dtc_s
  // Samples files and shards are not flown with guidance yet: exit 3, nothing written.
  const Run shard = run("--table monte-carlo --sample-range 0:4" + args);
  CHECK(shard.status == 3);
  CHECK(shard.out.empty());
  CHECK_THAT(shard.err, Catch::Contains("guided_two_stage.yaml:13:"));
}

TEST_CASE("targeting: the solved table, every table about the solved nominal, exit 4 when it fails", "[cli]") {
  // Under the sanitizers at 0.05 s: the solver meets its tolerances at any
  // step; what is checked here is the CLI's contract, not the step.
  const std::string step = test::sanitized ? " --step 0.05" : "";
  const std::string circular = test::source_path("configs/memo_circular.yaml");
  const Run t = run("--table targeting" + step + " '" + circular + "'");
  REQUIRE(t.status == 0);
  const std::vector<std::string> ls = lines(t.out);
  REQUIRE(ls.size() == 7);  // header, three parameters, three conditions
  CHECK(ls[0] == strapdown::io::targeting_header);
  CHECK(std::string(strapdown::io::targeting_header) == "item,initial,solved,unit");
  CHECK(ls[1].rfind("stages[3].burn_s,34,", 0) == 0);
  CHECK(ls[2].rfind("attitude_program[7].pitch_deg_s,0.1006,", 0) == 0);
  CHECK(ls[3].rfind("stages[2].coast_s,524,", 0) == 0);
  CHECK(ls[4].rfind("circular_altitude_km,", 0) == 0);
  CHECK(std::stod(cells(ls[4])[2]) == Approx(1000.0).margin(0.01));
  // The injection table flies the solved nominal: e below 1e-5.
  const Run inj = run("--table injection" + step + " '" + circular + "'");
  REQUIRE(inj.status == 0);
  const std::size_t at = inj.out.find("\neccentricity,");
  REQUIRE(at != std::string::npos);
  CHECK(std::stod(inj.out.substr(at + 14)) < 1e-5);
  // No targeting section: exit 3, nothing written.
  const Run none = run("--table targeting '" + nominal + "'");
  CHECK(none.status == 3);
  CHECK(none.out.empty());
  CHECK(none.err.find("needs a 'targeting' section") != std::string::npos);
  // An orbit out of reach: exit 4, the residual and iterations in the
  // message, nothing written, for the budget as for the targeting table.
  std::string text = slurp(circular);
  text.replace(text.find("circular_altitude_km: 1000.0}"), 29, "circular_altitude_km: 20000.0}\n  max_iterations: 2");
  const fs::path far = write_config("far.yaml", text);
  for (const std::string table : {"budget", "targeting"}) {
    const Run r = run("--table " + table + step + " '" + far.string() + "'");
    INFO(table << ": " << r.err);
    CHECK(r.status == 4);
    CHECK(r.out.empty());
    CHECK(r.err.find("targeting did not converge after") != std::string::npos);
    CHECK(r.err.find("residual") != std::string::npos);
  }
}

TEST_CASE("a near-circular orbit: the orbit table warns, with the errors' de of its total row, and an elliptic one does not", "[cli]") {
  // Expected: the warning's de is hypot(dex, dey) of the table's all,total
  // row (tables.hpp near_circular), at the message's four digits.
  const Run c = run("--table orbit --step 0.1 '" + test::source_path("configs/memo_circular.yaml") + "'");
  REQUIRE(c.status == 0);
  const std::vector<std::string> rows = lines(c.out);
  const std::vector<std::string> total = cells(rows.back()), head = cells(rows.front());
  REQUIRE(total[0] == "all");
  const auto column = [&](const std::string& name) {
    return std::stod(total[std::size_t(std::find(head.begin(), head.end(), name) - head.begin())]);
  };
  const double de = std::hypot(column("dex"), column("dey"));
  const std::size_t at = c.err.find("the errors' de = ");
  REQUIRE(at != std::string::npos);
  CHECK(c.err.find("warning: the injection orbit is near-circular") != std::string::npos);
  CHECK(std::stod(c.err.substr(at + 17)) == Approx(de).epsilon(1e-3));
  // The memo's orbit (e = 0.0036) with errors a hundredth of the memo's:
  // e is well above their de, and nothing is said.
  std::string text = slurp(nominal);
  const std::size_t inst = text.find("instruments:");
  REQUIRE(inst != std::string::npos);
  text = text.substr(0, inst) + "instruments:\n  gyro: {drift_deg_h: [0.001, 0.001, 0.001]}\n";
  const Run e = run("--table orbit --step 0.1 '" + write_config("elliptic.yaml", text).string() + "'");
  REQUIRE(e.status == 0);
  CHECK(e.err.find("near-circular") == std::string::npos);
  CHECK(lines(e.out).size() > 2);
}

TEST_CASE("Monte Carlo shards: --sample-range pieces merged by --samples-in give the table of one run", "[cli]") {
  // Expected: the CLI's own --samples 40 at the same seed and step (issue
  // 22: the same table to the last digit, and the same sample rows).
  const std::string step = " --step 0.1 ";  // coarse: these are the files' checks, not the flights'
  const auto shard = [&](const std::string& range, const std::string& extra = "") {
    const fs::path p = scratch() / ("shard_" + range.substr(0, range.find(':')) + extra.substr(extra.find_last_of(' ') + 1) + ".csv");
    const Run r = run("--table monte-carlo" + step + extra + " --sample-range " + range + " --samples-out '" + p.string() +
                      "' '" + nominal + "'");
    INFO(r.err);
    REQUIRE(r.status == 0);
    return p.string();
  };
  const std::string a = shard("0:10"), b = shard("10:25"), c = shard("25:40");
  const fs::path whole = scratch() / "whole_samples.csv";
  const Run one = run("--table monte-carlo" + step + "--samples 40 --samples-out '" + whole.string() + "' '" + nominal + "'");
  REQUIRE(one.status == 0);
  const auto merged = [&](const std::vector<std::string>& files) {
    std::string args;
    for (const std::string& f : files) args += " --samples-in '" + f + "'";
    return run("--table monte-carlo" + step + args + " '" + nominal + "'");
  };
  const Run m = merged({c, a, b});  // in any order
  INFO(m.err);
  REQUIRE(m.status == 0);
  CHECK(m.out == one.out);
  // Each shard's rows are the whole run's rows of its indices, to the bit.
  std::vector<std::string> rows;
  for (const std::string& f : {a, b, c}) {
    const std::vector<std::string> l = lines(slurp(f));
    CHECK(l[0] == lines(slurp(whole))[0]);  // the same run line
    rows.insert(rows.end(), l.begin() + 2, l.end());
  }
  const std::vector<std::string> w = lines(slurp(whole));
  CHECK(rows == std::vector<std::string>(w.begin() + 2, w.end()));
  CHECK(w[0].find(" seed=1 step_s=0.1 frame=local fingerprint=") != std::string::npos);
  // A missing shard, a shard given twice, a shard of another seed or of
  // another package: exit 3, the file named, nothing on stdout.
  const std::string other_seed = shard("10:25", " --seed 2");
  std::string text = slurp(nominal);
  text.replace(text.find("drift_deg_h: [0.1,"), 18, "drift_deg_h: [0.2,");
  const fs::path other = write_config("other_package.yaml", text);
  const fs::path other_samples = scratch() / "other_package_samples.csv";
  REQUIRE(run("--table monte-carlo" + step + "--sample-range 10:25 --samples-out '" + other_samples.string() + "' '" +
              other.string() + "'").status == 0);
  const std::vector<std::pair<std::vector<std::string>, std::string>> bad = {
      {{a, c}, c + ":3:1: samples 10 to 24 are missing"},
      {{a, b, b, c}, b + ":3:1: sample 10 is given twice"},
      {{a, other_seed, c}, other_seed + ":1:1: drawn with seed 2, this run's is 1"},
      {{a, other_samples.string(), c}, other_samples.string() + ":1:1: drawn with fingerprint"},
  };
  for (const auto& [files, message] : bad) {
    const Run r = merged(files);
    INFO(r.err);
    CHECK(r.status == 3);
    CHECK(r.out.empty());
    CHECK(r.err.find(message) != std::string::npos);
  }
  // Not a samples file: its line named.
  const fs::path junk = write_config("junk_samples.csv", "sample,dVv_m_s\n0,1\n");
  const Run j = merged({junk.string()});
  CHECK(j.status == 3);
  CHECK(j.err.find(junk.string() + ":1:1: the first line must be") != std::string::npos);
  // Usage: an empty range, both --samples and --sample-range, --samples-in
  // with flights asked for, a table that draws no samples.
  for (const char* args : {"--table monte-carlo --sample-range 5:5", "--table monte-carlo --sample-range 5",
                           "--table monte-carlo --samples 4 --sample-range 0:4",
                           "--table budget --sample-range 0:4"}) {
    INFO(args);
    const Run r = run(std::string(args) + " '" + nominal + "'");
    CHECK(r.status == 2);
    CHECK(r.out.empty());
  }
  const Run u = run("--table monte-carlo --samples-in '" + a + "' --samples-out x.csv '" + nominal + "'");
  CHECK(u.status == 2);
}

TEST_CASE("aiding: the budget tables and the Monte Carlo fly the filter, the others refuse it at the section, "
          "--aiding off flies it unaided",
          "[cli]") {
  // Issue 23's limit "--aiding off equals the config without aiding, to
  // the bit", for the budget and the Monte Carlo; the aided budget has the
  // sensor's row; the aided Monte Carlo is another run (its samples file's
  // fingerprint), refused in single precision at integration.monte_carlo;
  // a table that cannot fly the filter (the requirements, the phases of an
  // estimated term) exits 3 at the section, saying why.
  const std::string text = slurp(nominal);
  const fs::path aided =
      write_config("aided.yaml", text + "aiding:\n  gnss: {position_sigma_m: 5.0, interval_s: 1.0}\n  estimate: [gyro.drift]\n");
  const int line = int(lines(text).size()) + 2;  // the map's first key
  const Run check = run("--check '" + aided.string() + "'");
  CHECK(check.status == 0);
  CHECK(check.out.find(", aiding: gnss 810 measurements, ") != std::string::npos);  // 1 s to 810 s
  const Run budget = run("'" + aided.string() + "'");
  CHECK(budget.status == 0);
  CHECK(budget.out.find("\naiding,gnss,5,5,5,m,") != std::string::npos);
  CHECK(budget.out.find("\naiding,total,") != std::string::npos);
  // The history: the filter's 1 sigma before and after the update at 1 s.
  const Run history = run("--table history --every 100 '" + aided.string() + "'");
  CHECK(history.status == 0);
  const std::size_t at_1 = history.out.find("\n1,all,total,");
  CHECK(at_1 != std::string::npos);
  CHECK(history.out.find("\n1,all,total,", at_1 + 1) != std::string::npos);
  const Run mc = run("--table monte-carlo --samples 16 --step 0.05 '" + aided.string() + "'");
  CHECK(mc.status == 0);
  CHECK(mc.out.find("\nall,ratio,") != std::string::npos);
  CHECK(mc.out != run("--table monte-carlo --samples 16 --step 0.05 '" + nominal + "'").out);
  {
    std::string single_text = text;
    const std::string plain_integration = "integration: {method: rk4, step_s: 0.01}";
    REQUIRE(single_text.find(plain_integration) != std::string::npos);
    single_text.replace(single_text.find(plain_integration), plain_integration.size(),
                        "integration: {method: rk4, step_s: 0.01, monte_carlo: single}");
    const fs::path single =
        write_config("aided_single.yaml", single_text + "aiding:\n  gnss: {position_sigma_m: 5.0, interval_s: 1.0}\n");
    const Run refused = run("--table monte-carlo --samples 16 --step 0.05 '" + single.string() + "'");
    INFO(refused.err);
    CHECK(refused.status == 3);
    CHECK(refused.out.empty());
    CHECK(refused.err.find(single.string() + ":4:") != std::string::npos);
    CHECK(refused.err.find("integration.monte_carlo: single does not fly the aided filter") != std::string::npos);
    CHECK(refused.err.find("or fly the config unaided (--aiding off)\n") != std::string::npos);
    CHECK(run("--table monte-carlo --samples 16 --step 0.05 --aiding off '" + single.string() + "'").status == 0);
  }
  for (const std::string table : {"requirements", "phases"}) {
    const Run refused = run("--table " + table + " '" + aided.string() + "'");
    INFO(table << ": " << refused.err);
    CHECK(refused.status == 3);
    CHECK(refused.out.empty());
    CHECK(refused.err.find(aided.string() + ":" + std::to_string(line) + ":") != std::string::npos);
    CHECK(refused.err.find("cannot use 'aiding'") != std::string::npos);
    // The library says what to do in its own words; the CLI adds its flag
    // (Python its argument: python/tests/test_config.py).
    CHECK(refused.err.find("; fly the config unaided or remove 'aiding' (--aiding off)\n") != std::string::npos);
    io::TableRequest request;
    request.table = table;
    io::TableNotes notes;
    try {
      io::make_table(test::load_config(aided.string()), request, notes);
      FAIL("make_table flew the " << table << " table with aiding");
    } catch (const AidingError& e) {
      CHECK(std::string(e.what()).find("--") == std::string::npos);
    }
  }
  for (const std::string table : {"budget", "monte-carlo --samples 16 --step 0.05"}) {
    const Run off = run("--table " + table + " --aiding off '" + aided.string() + "'");
    const Run plain = run("--table " + table + " '" + nominal + "'");
    INFO(table << ": " << off.err);
    CHECK(off.status == 0);
    CHECK(!off.out.empty());
    CHECK(off.out == plain.out);
  }
  CHECK(run("--aiding maybe '" + nominal + "'").status == 2);
}
