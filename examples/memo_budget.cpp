// The memo's case built in code (no YAML): vehicle, pitch program and the
// GG87/GG116 instrument package, then the error budget at injection.
#include <strapdown/strapdown.hpp>

#include <cstdio>

int main() {
  using namespace strapdown;
  const double deg = units::rad_per_deg;

  Missiond mission;  // default constants: mu, R_e, g0 of docs/config.md
  mission.elevation_rad = 80.0 * deg;
  //                         name total  burnout thrust Isp   burn coast
  mission.vehicle.stages = {{"1", 51.53, 21.13, 146.0, 260.0, 54.0, 1.0},
                            {"2", 15.07, 6.42, 44.0, 275.0, 54.0, 1.0},
                            {"3", 4.27, 1.77, 5.0, 285.0, 142.0, 524.0},
                            {"4", 1.03, 0.39, 5.2, 275.0, 34.0, 0.0}};
  // Pitch rates in deg/s on [from, to) s (memo Table 2); gaps are zero rates.
  const double pitch[][3] = {{10, 20, 3.2},    {40, 55, 0.328}, {55, 75, 0.212},
                             {75, 110, 0.4},   {252, 752, 0.1006}};
  for (const auto& p : pitch)
    mission.program.segments.push_back({p[0], p[1], Vector3d(0.0, p[2] * deg, 0.0)});

  // Per axis (x, y, z), written in the memo's units (deg/h, deg/h/g, g or
  // dimensionless) and taken to SI, which the library holds.
  InstrumentErrorsd package;
  package[Coefficient::drift] << 0.1, 0.1, 0.1;
  package[Coefficient::g_drift] << 1.0, 0.0, 0.0;
  package[Coefficient::g2_drift] << 0.15, 0.0, 0.0;
  package[Coefficient::gyro_scale_factor] << 5e-4, 5e-4, 5e-4;
  package[Coefficient::bias] << 1e-4, 1e-4, 1e-4;
  package[Coefficient::pulse_rebalance] << 1e-4, 1e-4, 1e-4;
  package[Coefficient::accel_scale_factor] << 5e-4, 5e-4, 5e-4;
  package = from_config_units(package, mission.constants.g0_m_s2);

  const std::vector<BudgetRowd> rows = budget(mission, package);  // RK4, 0.01 s
  const BudgetRowd& all = rows.back();                            // all,total
  std::printf("all instruments: dVv = %.3f m/s, dVh = %.3f m/s, dVc = %.3f m/s, "
              "dRv = %.3f km, dRh = %.3f km, dRc = %.3f km, dH = %.3f km, E = %.3fe-3\n",
              all.dv_m_s(0), all.dv_m_s(1), all.dv_m_s(2), all.dr_m(0) / 1e3, all.dr_m(1) / 1e3,
              all.dr_m(2) / 1e3, all.dH_m / 1e3, all.E * 1e3);
}
