// The inverse problem: allocations recomputed as budgets meet the
// tolerances they were derived from.

#include "strapdown/analysis/requirements.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

using namespace strapdown;

namespace {

// Memo-like tolerances: dVv, dVh 5 m/s; dVc 10 m/s; dRv 2 km; dH 5 km.
std::vector<Tolerance> memo_like() {
  return {{0, 5.0}, {1, 5.0}, {2, 10.0}, {3, 2.0e3}, {6, 5.0e3}};
}

}  // namespace

TEST_CASE("requirements: balanced, alone and spec-scale allocations meet the tolerances", "[physics]") {
  const io::Config& cfg = test::nominal_config();
  const Missiond& m = cfg.mission();
  const std::vector<Tolerance> tol = memo_like();
  const Requirements req = requirements(m, cfg.instruments, tol, Rk4Propagatord{cfg.integration.step_s});
  REQUIRE(req.rows.size() == 7);  // the memo's seven configured coefficients

  // The balanced allocation: every tolerance met, the tightest exactly.
  const auto balanced = test::scaled(cfg.instruments, [&](Coefficient c) {
    for (const RequirementRow& r : req.rows)
      if (r.coefficient == c) return r.balanced / r.configured;
    return 0.0;
  });
  const BudgetRowd total = budget(m, balanced, cfg.integration.step_s).back();
  CHECK(test::worst_use(total, tol) == Approx(1.0).epsilon(1e-9));

  // Each coefficient alone at alone_max meets its binding tolerance exactly.
  for (const RequirementRow& r : req.rows) {
    INFO(info(r.coefficient).name << " alone_max " << r.alone_max << " binding " << columns()[r.binding].name);
    CHECK(r.balanced < r.alone_max);
    const auto alone = test::scaled(cfg.instruments, [&](Coefficient c) {
      return c == r.coefficient ? r.alone_max / r.configured : 0.0;
    });
    std::size_t which = 99;
    CHECK(test::worst_use(budget(m, alone, cfg.integration.step_s).back(), tol, &which) == Approx(1.0).epsilon(1e-9));
    CHECK(which == r.binding);
  }

  // The whole spec times F meets the binding tolerance exactly.
  std::size_t which = 99;
  const auto spec = test::scaled(cfg.instruments, [&](Coefficient) { return req.spec_scale; });
  CHECK(test::worst_use(budget(m, spec, cfg.integration.step_s).back(), tol, &which) == Approx(1.0).epsilon(1e-9));
  CHECK(which == req.spec_binding);
  // The memo's all-instruments dH is 11.1 km against 5 km allowed: F < 1.
  CHECK(req.spec_scale < 1.0);
}
