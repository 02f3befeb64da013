/* Thickness design of structures: per-tile energy targets give h = h0 (T/E)^(1/3); a slope
 * target h = (S/U')^(1/3) with U' the slope of the unit-thickness energy (an independent central
 * difference of the engine); a profile 8 E(t) doubles the thickness; a fixed budget kept; scaled
 * conformal copies; refused requests.  Tolerances: 1e-10 relative for the analytic designs (the
 * optimiser's ftol 1e-16 on a squared misfit gives h to ~1e-8 at worst; measured ~1e-15). */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "curvefold.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static cf_status load(const char *name, const char *const *sets, size_t n, cf_problem *p)
{
  char path[512];
  snprintf(path, sizeof path, "%s/%s", CF_PROBLEMS_DIR, name);
  cf_diag d;
  cf_status st = cf_problem_load(path, sets, n, p, &d);
  if (st != CF_OK) printf("cannot load %s: %s\n", path, d.msg);
  return st;
}

/* the structure's tile energies at t (the engine) */
static void energies(cf_problem *p, double t, double E[2])
{
  p->structure->t = t;
  cf_tcell_build(p->structure, NULL, 0);
  cf_tstructure_energy(p->structure, p->copies, E);
}

/* dE/dt at t of the structure's total energy: the 4-point central difference, step dl */
static double slope4(cf_problem *p, double t, double dl)
{
  double E[4][2], off[4] = {-2, -1, 1, 2};
  for (int q = 0; q < 4; q++) energies(p, t + off[q] * dl, E[q]);
  return (8 * ((E[2][0] + E[2][1]) - (E[1][0] + E[1][1])) - ((E[3][0] + E[3][1]) - (E[0][0] + E[0][1]))) / (12 * dl);
}

int main(void)
{
  cf_problem p;
  if (load("translation.yaml", NULL, 0, &p) != CF_OK) return 1;
  double E0[2];
  energies(&p, 0, E0);
  cf_design_opts o;
  cf_design_opts_default(&o);
  o.goal = CF_GOAL_STIFFNESS;
  o.ntargets = 2;
  o.targets[0] = (cf_design_target){0, 0, 0, 1e-6};
  o.targets[1] = (cf_design_target){0, 1, 0, 2e-6};
  cf_tdesign r;
  cf_diag d;
  cf_status st = cf_tdesign_run(&p, &o, &r, &d);
  check_int(st, CF_OK, "per-tile energy targets of a translation structure are designed");
  double h = p.thickness;
  check_rel(r.h[0], h * cbrt(1e-6 / E0[0]), 1e-10, "tile 1: h = h0 (T/E)^(1/3) (1e-10)");
  check_rel(r.h[1], h * cbrt(2e-6 / E0[1]), 1e-10, "tile 2: h = h0 (T/E)^(1/3) (1e-10)");
  check_true(r.verified && r.model_error < 1e-12, "verified: the engine rebuilt with the design agrees with the model (1e-12)");
  check_true(r.gradient_error < 1e-6, "the objective's exact gradient matches central differences (1e-6)");
  cf_tdesign_clear(&r);
  /* a slope target on a family: U'(t) by an independent 2-point central difference (step 1e-4,
   * error ~1e-8 relative) */
  cf_problem_clear(&p);
  const char *fam[] = {"structure.cell.tile1.angle=0.7 + 0.4*s*t + 0.1*sin(3*s)"};
  if (load("translation.yaml", fam, 1, &p) != CF_OK) return 1;
  double Ep[2], Em[2];
  energies(&p, 1 + 1e-4, Ep);
  energies(&p, 1 - 1e-4, Em);
  double dU = ((Ep[0] + Ep[1]) - (Em[0] + Em[1])) / 2e-4 / pow(p.thickness, 3);
  cf_design_opts_default(&o);
  o.goal = CF_GOAL_STIFFNESS;
  o.ntargets = 1;
  o.targets[0] = (cf_design_target){1, 2, 1, 3e-6};
  o.tiles = 3;
  st = cf_tdesign_run(&p, &o, &r, &d);
  check_int(st, CF_OK, "a slope target dE/dt is designed");
  check_rel(r.rows[0].after, 3e-6, 1e-9, "the designed structure's slope dE/dt (engine, 4-point difference) = the target (1e-9)");
  /* with one tile designed the answer is unique: h1^3 U1' + h2^3 U2' = S; S = h^3 (2 U1' + U2')
   * asks for h1 = 2^(1/3) h */
  cf_tdesign_clear(&r);
  o.tiles = 1;
  double h3 = pow(p.thickness, 3), U1p = (Ep[0] - Em[0]) / 2e-4 / h3, U2p = (Ep[1] - Em[1]) / 2e-4 / h3;
  printf("U1' %.9g U2' %.9g\n", U1p, U2p);
  o.targets[0].value = h3 * (2 * U1p + U2p);
  st = cf_tdesign_run(&p, &o, &r, &d);
  check_int(st, CF_OK, "a slope target with tile 1 designed alone");
  check_rel(r.h[0], cbrt(2.0) * p.thickness, 1e-7,
            "tile 1: h = 2^(1/3) h0 for S = h^3 (2 U1' + U2'), U' from central differences (1e-7: the differences' error)");
  check_rel(r.h[1], p.thickness, 1e-15, "tile 2 keeps its thickness");
  (void)dU;
  cf_tdesign_clear(&r);
  /* the slope rule is the design module's, the crease's: 4 states t +- d, t +- 2d with d = 1e-3
   * max(1, |t|) (at t = 2: d = 2e-3); the designed structure's energies by the engine at those
   * states give the row's slope to rounding (1e-12 relative); the target 1.5 times the file's */
  {
    double S0 = slope4(&p, 2, 2e-3);
    cf_design_opts_default(&o);
    o.goal = CF_GOAL_STIFFNESS;
    o.ntargets = 1;
    o.targets[0] = (cf_design_target){1, 2, 2, 1.5 * S0};
    st = cf_tdesign_run(&p, &o, &r, &d);
    check_int(st, CF_OK, "a slope target at t = 2 is designed");
    check_rel(r.rows[0].before, S0, 1e-12, "the file's slope is the crease design's 4-point rule with step 1e-3 max(1, |t|) (1e-12)");
    p.structure->htile[0] = r.h[0], p.structure->htile[1] = r.h[1];
    check_rel(r.rows[0].after, slope4(&p, 2, 2e-3), 1e-12, "and so is the designed structure's (1e-12)");
    check_rel(r.rows[0].after, 1.5 * S0, 1e-9, "which meets the target (1e-9)");
  }
  cf_tdesign_clear(&r);
  cf_problem_clear(&p);
  /* a profile 8 E(t) doubles both tiles' thickness */
  const char *cyl[] = {"structure.cell.crease.x=0.1*t*sin(2*pi*s)", "structure.cell.offsets=[1.3, 1.3]",
                       "structure.cell.thickness=[0.01, 0.02]"};
  if (load("buckled-cylinder.yaml", cyl, 3, &p) != CF_OK) return 1;
  /* E(t) is not an expression we can hand over; a profile that scales the file's: the cell's energy
   * grows like t^2 A(t); target the file's thickness doubled on tile 1 only, E* = 8 E1 + E2 at two
   * states, with tile 1 designed */
  double Ea[2], Eb[2];
  energies(&p, 0.8, Ea);
  energies(&p, 1.2, Eb);
  cf_design_opts_default(&o);
  o.goal = CF_GOAL_STIFFNESS;
  o.ntargets = 2;
  o.tiles = 1;
  o.targets[0] = (cf_design_target){0, 2, 0.8, 8 * Ea[0] + Ea[1]};
  o.targets[1] = (cf_design_target){0, 2, 1.2, 8 * Eb[0] + Eb[1]};
  st = cf_tdesign_run(&p, &o, &r, &d);
  check_int(st, CF_OK, "E* = 8 E1 + E2 at two states, tile 1 designed");
  check_rel(r.h[0], 0.02, 1e-10, "tile 1's thickness doubles (1e-10)");
  check_abs(r.worst, 0, 1e-12, "both targets met (1e-12)");
  cf_tdesign_clear(&r);
  /* the profile goal is the crease's: the rms of E - E* relative to the rms of E* over the path's
   * samples (E* = 5e-5 t^2 is not met exactly: a misfit stays); the goal the
   * design reports is that of its rows to rounding (1e-12), and the engine agrees with the model */
  cf_design_opts_default(&o);
  o.goal = CF_GOAL_PROFILE;
  o.profile = "5e-5*t^2";
  o.t0 = 0.5, o.t1 = 1.5, o.path_n = 4;
  st = cf_tdesign_run(&p, &o, &r, &d);
  check_int(st, CF_OK, "a structure's profile design");
  {
    double num0 = 0, num1 = 0, den = 0;
    for (int i = 0; i < r.nrows; i++) {
      num0 += pow(r.rows[i].before - r.rows[i].target, 2), num1 += pow(r.rows[i].after - r.rows[i].target, 2);
      den += r.rows[i].target * r.rows[i].target;
    }
    check_true(r.nrows == 4 && r.rows[3].t == 1.5, "its rows are the path's samples t0 + (t1 - t0) k/n, k = 1..n");
    check_rel(r.goal_before, sqrt(num0 / den), 1e-12, "goal before = rms(E - E*)/rms(E*) (1e-12)");
    check_rel(r.goal_after, sqrt(num1 / den), 1e-12, "goal after = rms(E - E*)/rms(E*) (1e-12)");
    check_true(r.goal_after < r.goal_before, "the design lowers it");
    check_true(r.verified && r.model_error < 1e-12, "the structure's model = the engine at every state (1e-12)");
    check_true(r.gradient_error < 1e-6, "the structure's exact gradient matches central differences (1e-6)");
  }
  cf_tdesign_clear(&r);
  /* a fixed budget: the volume kept to 1e-9 while the total energy target is met */
  cf_design_opts_default(&o);
  o.goal = CF_GOAL_STIFFNESS;
  o.ntargets = 1;
  o.targets[0] = (cf_design_target){0, 2, 1, 0.5 * (Ea[0] + Ea[1] + Eb[0] + Eb[1])};
  o.budget = CF_BUDGET_FIXED;
  st = cf_tdesign_run(&p, &o, &r, &d);
  check_int(st, CF_OK, "a total energy target under a fixed volume");
  check_rel(r.volume_after, r.volume_before, 1e-9, "the volume is kept (1e-9)");
  check_abs(r.worst, 0, 1e-9, "and the target met (1e-9)");
  cf_tdesign_clear(&r);
  /* refused requests */
  cf_design_opts_default(&o);
  check_int(cf_tdesign_run(&p, &o, &r, &d), CF_EINVAL, "the branch goal is refused for a structure");
  check_true(strstr(d.msg, "no branches") != NULL, "with the reason");
  cf_tdesign_clear(&r);
  o.goal = CF_GOAL_STIFFNESS;
  check_int(cf_tdesign_run(&p, &o, &r, &d), CF_EINVAL, "a stiffness goal without targets is refused");
  cf_tdesign_clear(&r);
  o.ntargets = 1;
  o.targets[0] = (cf_design_target){0, 2, 1, 1e6};
  st = cf_tdesign_run(&p, &o, &r, &d);
  check_int(st, CF_EDESIGN, "a target no thickness within the bounds reaches is reported (CF_EDESIGN)");
  check_rel(r.h[0], 5 * p.thickness, 1e-9, "the best try is the thickest sheet allowed");
  cf_tdesign_clear(&r);
  cf_problem_clear(&p);
  /* scaled conformal copies: E = sum_p eta^(3p) h^3 U, the target met */
  if (load("conformal.yaml", NULL, 0, &p) != CF_OK) return 1;
  double Ec[2];
  energies(&p, 0, Ec);
  cf_design_opts_default(&o);
  o.goal = CF_GOAL_STIFFNESS;
  o.ntargets = 2;
  o.targets[0] = (cf_design_target){0, 0, 0, 2 * Ec[0]};
  o.targets[1] = (cf_design_target){0, 1, 0, 0.5 * Ec[1]};
  st = cf_tdesign_run(&p, &o, &r, &d);
  check_int(st, CF_OK, "a conformal structure's tiles are designed");
  check_rel(r.h[0], p.thickness * cbrt(2.0), 1e-10, "conformal tile 1: h = h0 2^(1/3) (1e-10)");
  check_rel(r.h[1], p.thickness * cbrt(0.5), 1e-10, "conformal tile 2: h = h0 (1/2)^(1/3) (1e-10)");
  cf_tdesign_clear(&r);
  cf_problem_clear(&p);
  /* a Miura vertex: one thickness per sector; targets on the sheet left and right of the vertex;
   * the sectors' areas add to the flat rectangle's 2b x (the directrix's arc length) */
  if (load("miura-vertex.yaml", NULL, 0, &p) != CF_OK) return 1;
  cf_miura_build(p.vertex, NULL, 0);
  double EL = p.vertex->side_energy[0], ER = p.vertex->side_energy[1];
  cf_design_opts_default(&o);
  o.goal = CF_GOAL_STIFFNESS;
  o.ntargets = 2;
  o.targets[0] = (cf_design_target){0, 0, 0, 2 * EL};
  o.targets[1] = (cf_design_target){0, 1, 0, 1.5 * ER};
  st = cf_tdesign_run(&p, &o, &r, &d);
  check_int(st, CF_OK, "a vertex's sectors are designed for targets on either side of it");
  check_true(r.K == 4 && r.verified, "four sectors designed, verified by the engine");
  /* the sectors' parts left and right of the vertex are per-state selection weights of the design
   * module's model: rebuilt by the engine, the vertex agrees with it to rounding */
  check_true(r.model_error < 1e-12, "the vertex's model (selection weights per state and sector) = the engine (1e-12)");
  check_true(r.gradient_error < 1e-6, "the vertex design's exact gradient matches central differences (1e-6)");
  check_abs(r.worst, 0, 1e-10, "both targets met (1e-10)");
  /* the arc length of y = 0.3 (1 - cos s) over [-1, 1], Simpson on 2e5 steps */
  double arc = 0;
  for (int k = 0; k <= 200000; k++) {
    double u = -1 + 2.0 * k / 200000, y1 = 0.3 * sin(u);
    arc += (k == 0 || k == 200000 ? 1 : (k % 2 ? 4 : 2)) * sqrt(1 + y1 * y1);
  }
  arc *= 2.0 / 200000 / 3;
  check_rel(r.volume_before, p.thickness * 2 * 1.2 * arc, 1e-12, "the sectors' flat areas add to the rectangle 2b x arc (1e-12)");
  cf_tdesign_clear(&r);
  /* scaling every sector: the total 8 E is reached (not uniquely: verified and met) */
  o.ntargets = 1;
  o.targets[0] = (cf_design_target){0, 2, 0, 8 * (EL + ER)};
  st = cf_tdesign_run(&p, &o, &r, &d);
  check_int(st, CF_OK, "a vertex's total energy target");
  check_abs(r.worst, 0, 1e-10, "met (1e-10)");
  cf_tdesign_clear(&r);
  cf_design_opts_default(&o);
  check_int(cf_tdesign_run(&p, &o, &r, &d), CF_EINVAL, "the branch goal is refused for a vertex");
  check_true(strstr(d.msg, "a vertex has no branches") != NULL, "naming the vertex");
  cf_tdesign_clear(&r);
  cf_problem_clear(&p);
  {
    /* design.json holds JSON numbers only: a value that is not finite (a state the engine could
     * not fold) is null, never printf's "nan" or "inf" (which no JSON reader takes) */
    cf_tdesign w;
    memset(&w, 0, sizeof w);
    cf_tdesign_row row = {1.0, 0, 2, 1e-6, 2e-6, 1e-6, (double)NAN};
    w.K = 2, w.h[0] = w.h[1] = 0.01, w.nrows = 1, w.rows = &row;
    w.goal_before = 0.5, w.goal_after = (double)NAN, w.worst = (double)INFINITY, w.model_error = (double)NAN;
    w.algorithm = "LD_SLSQP";
    cf_design_opts_default(&o);
    o.goal = CF_GOAL_STIFFNESS;
    char dir[] = "/tmp/cf_tdesign_jsonXXXXXX";
    check_true(mkdtemp(dir) != NULL, "a scratch folder");
    check_int(cf_write_tdesign_files(&w, &o, "x.yaml", dir, 0), CF_OK, "design files with values that are not finite");
    char path[256], buf[8192] = {0};
    snprintf(path, sizeof path, "%s/design.json", dir);
    FILE *f = fopen(path, "r");
    size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
    if (f) fclose(f);
    check_true(n > 0 && strstr(buf, "\"goal_after\":null") && strstr(buf, "\"worst_after\":null") &&
                   strstr(buf, "\"model_vs_engine\":null") && strstr(buf, "\"after\":null") && strstr(buf, "\"goal_before\":0.5"),
               "design.json writes null for NaN and infinity, the finite values as numbers");
    check_true(!strstr(buf, "nan") && !strstr(buf, "inf"), "design.json has no nan or inf");
    static const char *files[] = {"design.json", "design.csv", "overrides.txt"};
    for (int k = 0; k < 3; k++) {
      snprintf(path, sizeof path, "%s/%s", dir, files[k]);
      remove(path);
    }
    remove(dir);
  }
  return check_summary();
}
