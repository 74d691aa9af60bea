// GLPK's answer to tightfit's 3-variable LP (max c.x over a box and half-spaces a.x <= b): the oracle
// of tests/property/lp_oracle_test.cpp, and the library row of bench/bench_polytope.cpp, which times
// the hand-written solver against it.  The consumer links GLPK (find_library(GLPK_LIBRARY glpk)).
#pragma once

#include <glpk.h>

#include <vector>

#include "tightfit/polytope.hpp"

namespace tightfit_support {

using tightfit::HalfSpace;
using tightfit::Vec3;

struct GlpkResult {
  bool feasible = false;
  double value = 0.0;
  Vec3 x{};
};

/// max c.x over lo <= x <= hi and hs (without hs[skip]).  GLPK solves in units of `unit` (x / unit):
/// its tolerances are relative to 1 + |bound|, and a cell of scale 100 would otherwise get 1e-6.
inline GlpkResult glpk_max(const std::vector<HalfSpace>& hs, const Vec3& c, const Vec3& lo, const Vec3& hi,
                    int skip = -1, double unit = 1.0) {
  glp_term_out(GLP_OFF);
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MAX);
  glp_add_cols(lp, 3);
  for (int j = 0; j < 3; ++j) {
    glp_set_col_bnds(lp, j + 1, lo[j] == hi[j] ? GLP_FX : GLP_DB, lo[j] / unit, hi[j] / unit);
    glp_set_obj_coef(lp, j + 1, c[j]);
  }
  std::vector<int> ia{0}, ja{0};
  std::vector<double> ar{0.0};
  int rows = 0;
  for (std::size_t i = 0; i < hs.size(); ++i) {
    if (static_cast<int>(i) == skip) continue;
    ++rows;
    glp_add_rows(lp, 1);
    glp_set_row_bnds(lp, rows, GLP_UP, 0.0, hs[i].b / unit);
    for (int j = 0; j < 3; ++j) {
      ia.push_back(rows);
      ja.push_back(j + 1);
      ar.push_back(hs[i].a[j]);
    }
  }
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.tol_bnd = 1e-10;  // GLPK's default 1e-7 is looser than the comparison below
  parm.tol_dj = 1e-10;
  glp_simplex(lp, &parm);
  // With rows at angles of 1e-6 the floating-point simplex has reported "no feasible" for cells with
  // a deep interior; the exact simplex (rational arithmetic, from the same basis) settles it.
  if (glp_get_status(lp) != GLP_OPT) glp_exact(lp, &parm);
  GlpkResult r;
  r.feasible = glp_get_status(lp) == GLP_OPT;
  if (r.feasible) {
    r.value = glp_get_obj_val(lp) * unit;
    for (int j = 0; j < 3; ++j) r.x[j] = glp_get_col_prim(lp, j + 1) * unit;
  }
  glp_delete_prob(lp);
  return r;
}

}  // namespace tightfit_support
