/* Folding paths: the paper's two fixed motions against the closed form; optimised paths of a
 * two-parameter problem against the graph-search / fast-marching reference, for several
 * NLopt algorithms; every result re-checked; infeasible ends reported; determinism of a
 * seeded global algorithm. */
#include "check.h"
#include "curvefold.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RTOL_CLOSED 1e-11
#define REF_TOL 0.005 /* the 0.5 % */

static const char *annulus =
    "crease:\n"
    "  s: [0, 1.5707963267948966]\n"
    "  reference: {kappa0: 1, start: [1, 0], heading_deg: 90}\n"
    "  folded: {kappa: \"1 + t\", tau: 0}\n"
    "tiles:\n"
    "  left:  {boundary: {circle: {center: [0, 0], radius: 0.5}}}\n"
    "  right: {boundary: {circle: {center: [0, 0], radius: 1.5}}}\n"
    "t: 1\n";

static double closed(double k, double tau)
{
  double K = k * k + tau * tau - 1;
  return 3.14159265358979323846 / 48 * K / 2 * log((2.25 * K - tau * tau) / (0.25 * K - tau * tau));
}

static int load(cf_problem *p, const char *const *sets, size_t n)
{
  cf_diag d;
  if (cf_problem_parse(annulus, strlen(annulus), "annulus", sets, n, p, &d) != CF_OK) {
    printf("parse: %s\n", d.msg);
    return -1;
  }
  return 0;
}

int main(void)
{
  cf_problem p;
  cf_path r;
  cf_diag d;

  /* the paper's two motions as fixed paths: E(t) equals the closed form at every t */
  const char *motion2[] = {"crease.folded.tau=7*t^2*(t-1)^2"};
  for (int m = 0; m < 2; m++) {
    load(&p, motion2, (size_t)m);
    check_int(cf_path_fixed(&p, 0, 1, 101, &r, &d), CF_OK, "a fixed motion is evaluated");
    double worst = 0;
    for (long i = 1; i < r.nsamples; i++) {
      double t = r.samples[i].t, tau = m ? 7 * t * t * (t - 1) * (t - 1) : 0;
      worst = fmax(worst, fabs(r.samples[i].E[2] - closed(1 + t, tau)) / closed(1 + t, tau));
    }
    check_abs(worst, 0, RTOL_CLOSED, m ? "motion 2 (tau = 7 t^2 (t-1)^2): E(t) matches the closed form"
                                       : "motion 1 (kappa = 1 + t, tau = 0): E(t) matches the closed form");
    check_true(r.verified, "the fixed motion is a fold at every t > 0");
    check_rel(r.peak, closed(2, 0), RTOL_CLOSED, "its peak is the end state's energy");
    cf_path_clear(&r);
    cf_problem_clear(&p);
  }

  /* optimised: from the flat sheet to (kappa, tau) = (2, 0.8) */
  const char *end[] = {"crease.folded.kappa=2", "crease.folded.tau=0.8"};
  load(&p, end, 2);
  cf_path_opts o;
  cf_path_opts_default(&o);
  o.objective = CF_PATH_INTEGRAL;
  o.reference_n = 401;
  cf_path ref;
  check_int(cf_path_graph(&p, &o, &ref, &d), CF_OK, "the fast-marching reference is computed");
  printf("integral reference %.10g (grid error %.3g)\n", ref.reference, ref.reference_err);
  const char *algs[] = {"LD_SLSQP", "LD_MMA", "LD_CCSAQ", "LN_COBYLA", "AUGLAG"};
  for (int k = 0; k < 5; k++) {
    o.algorithm = algs[k];
    o.images = 8;
    o.maxeval = 1500;
    cf_status st = cf_path_optimize(&p, &o, &r, &d);
    char what[200];
    snprintf(what, sizeof what, "%s: the integral path is optimised", algs[k]);
    check_int(st, CF_OK, what);
    printf("%-10s integral %.10g (%+.4f%%), %d evaluations, %.3f s, verified %d\n", algs[k], r.integral,
           100 * (r.integral - ref.reference) / ref.reference, r.nlopt_evals, r.seconds, r.verified);
    snprintf(what, sizeof what, "%s: the path passes the dense re-check", algs[k]);
    check_true(r.verified, what);
    snprintf(what, sizeof what, "%s: the result is a crease path that keeps its options (the algorithm's name)", algs[k]);
    check_true(r.kind == CF_PATH_CREASE && r.opts.algorithm == algs[k] && r.opts.images == 8, what);
    snprintf(what, sizeof what, "%s: the integral is within 0.5%% of the reference", algs[k]);
    check_abs((r.integral - ref.reference) / ref.reference, 0, REF_TOL, what);
    snprintf(what, sizeof what, "%s: the integral is not below the reference by more than its grid error", algs[k]);
    check_true(r.integral >= ref.reference - ref.reference_err, what);
    snprintf(what, sizeof what, "%s: the path is below the straight one (0.2416877)", algs[k]);
    check_true(r.integral < 0.2416877, what);
    cf_path_clear(&r);
  }
  cf_path_clear(&ref);

  /* a fold-angle bound: just above the end's 120 degrees the path is verified and every re-check
   * sample stays below it (the graph's states too); below 120 the end itself is refused */
  {
    cf_path_opts oa;
    cf_path_opts_default(&oa);
    oa.objective = CF_PATH_INTEGRAL;
    oa.images = 8;
    oa.max_fold_angle = 120.5 * 3.14159265358979323846 / 180;
    check_int(cf_path_optimize(&p, &oa, &r, &d), CF_OK, "a path under a fold-angle bound of 120.5 degrees is optimised");
    check_true(r.verified, "it passes the dense re-check");
    double worst = 0;
    for (long i = 1; i < r.nsamples; i++) {
      double k = r.samples[i].q[0]; /* constant kappa: the fold angle is pi - 2 asin(kappa0/kappa) */
      worst = fmax(worst, 180 - 2 * asin(1 / k) * 180 / 3.14159265358979323846);
    }
    check_true(worst <= 120.5 + 1e-9, "every re-check sample folds to at most 120.5 degrees");
    cf_path_clear(&r);
    oa.max_fold_angle = 110 * 3.14159265358979323846 / 180;
    check_int(cf_path_optimize(&p, &oa, &r, &d), CF_EANGLE, "an end state beyond the fold-angle bound is refused (CF_EANGLE)");
    check_true(strstr(d.msg, "beyond the bound") != NULL, "with a message naming the angle and the bound");
    cf_path_clear(&r);
  }

  /* the barrier: the peak of an energy rising toward the end is the end's energy */
  o.objective = CF_PATH_BARRIER;
  o.algorithm = "LD_SLSQP";
  o.images = 16;
  check_int(cf_path_graph(&p, &o, &ref, &d), CF_OK, "the minimax reference is computed");
  check_rel(ref.reference, closed(2, 0.8), 1e-12, "the minimax Dijkstra barrier is the end's energy");
  check_int(cf_path_optimize(&p, &o, &r, &d), CF_OK, "the barrier path is optimised");
  check_true(r.verified, "the barrier path passes the dense re-check");
  check_rel(r.peak, ref.reference, REF_TOL, "the barrier is within 0.5% of the reference");
  check_true(r.objective_value >= r.peak - 1e-9, "the epigraph variable bounds the re-checked peak");
  /* a sound barrier: bounded below by the end states' energies, so it reaches the end's energy
   * exactly here (before, it stopped 1 % above it, where its first guess started) */
  check_rel(r.objective_value, closed(2, 0.8), 1e-9, "the barrier's value is the end's energy (1e-9)");
  cf_path_clear(&r);
  cf_path_clear(&ref);

  /* a seeded global algorithm gives the same path twice */
  o.algorithm = "GN_ISRES";
  o.images = 3;
  o.maxeval = 400;
  o.objective = CF_PATH_INTEGRAL;
  cf_path r2;
  cf_path_optimize(&p, &o, &r, &d);
  cf_path_optimize(&p, &o, &r2, &d);
  check_true(memcmp(r.pts, r2.pts, (size_t)r.npts * (size_t)r.D * sizeof(double)) == 0,
             "GN_ISRES with a fixed seed is deterministic");
  check_true(r.verified || r.fail_status != 0, "a global run is either verified or says why not");
  cf_path_clear(&r);
  cf_path_clear(&r2);
  cf_problem_clear(&p);

  /* an obstacle: from (4.5, 0.6) to (4.5, -0.6) the straight path passes where the crease,
   * a helix of more than one turn, comes closer to itself than the gap; the optimal path goes
   * around that region (through kappa < 4 at tau = 0), and every constraint holds */
  {
    cf_problem h;
    cf_diag hd;
    const char *hs[] = {"crease.folded.kappa=4.5", "crease.folded.tau=0.6 - 1.2*t"};
    load(&h, hs, 2);
    cf_path_opts_default(&o);
    o.objective = CF_PATH_INTEGRAL;
    o.start_t_given = 1;
    o.t_start = 0;
    cf_path straight;
    memset(&straight, 0, sizeof straight);
    straight.modes_kappa = straight.modes_tau = 1;
    straight.D = 2;
    straight.npts = 2;
    double pts[4] = {4.5, 0.6, 4.5, -0.6};
    straight.pts = malloc(sizeof pts);
    memcpy(straight.pts, pts, sizeof pts);
    cf_path_check(&h, &straight, &o);
    check_true(!straight.verified && straight.fail_status == CF_ESELF,
               "the straight path fails: the crease comes closer to itself than the gap");
    cf_path_clear(&straight);
    check_int(cf_path_optimize(&h, &o, &r, &hd), CF_OK, "the path around the obstacle is optimised");
    check_true(r.verified, "every constraint holds on the re-checked path around the obstacle");
    check_true(strcmp(r.initial, "graph search") == 0, "the first guess came from the graph search");
    double kmin = 10;
    for (long i = 0; i < r.nsamples; i++)
      if (fabs(r.samples[i].q[1]) < 0.05) kmin = fmin(kmin, r.samples[i].q[0]);
    check_true(kmin < 4.0, "the path crosses tau = 0 only where the helix makes less than a turn");
    o.reference_n = 601;
    cf_path_graph(&h, &o, &ref, &hd);
    printf("obstacle: integral %.10g, reference %.10g (grid error %.3g), %+.3f%%\n", r.integral, ref.reference,
           ref.reference_err, 100 * (r.integral - ref.reference) / ref.reference);
    check_abs((r.integral - ref.reference) / ref.reference, 0, REF_TOL, "around the obstacle: within 0.5% of the reference");
    check_true(r.integral >= ref.reference - ref.reference_err, "around the obstacle: not below the reference by more than its grid error");
    cf_path_clear(&ref);
    cf_path_clear(&r);
    /* the crease's self-distance near tau = 0, where the helix's turns are 2 pi |tau|/w^2 apart:
     * the re-check's margin_self against the chord's minimum found here independently (Newton on
     * d/dD of (tau D/w)^2 + (2 kappa/w^2 sin(w D/2))^2 from one turn, D = 2 pi/w), for the helix
     * (one coefficient each) and through the general pair search (kappa with a second Legendre
     * coefficient of 1e-12, so that the crease is not recognised as a helix).  Tolerances: 1e-9
     * relative for the closed form (the golden section converges to 1e-15 in D), 1e-8 relative
     * for the pair search (the Magnus points' error, O(h^4): 2.4e-10 measured) */
    for (int general = 0; general < 2; general++)
      for (int it = 0; it < 3; it++) {
        double tau = it == 0 ? 1e-6 : it == 1 ? 1e-3 : 0.05, k = 5, w = hypot(k, tau), D = 2 * 3.14159265358979323846 / w;
        for (int n = 0; n < 50; n++) { /* Newton on g'(D) = 0, g = a^2 D^2 + b^2 sin^2(w D/2) */
          double a = tau / w, b = 2 * k / (w * w);
          double g1 = 2 * a * a * D + b * b * w / 2 * sin(w * D), g2 = 2 * a * a + b * b * w * w / 2 * cos(w * D);
          D -= g1 / g2;
        }
        double want = hypot(tau * D / w, 2 * k / (w * w) * sin(w * D / 2));
        cf_path sp;
        memset(&sp, 0, sizeof sp);
        sp.modes_kappa = general ? 2 : 1;
        sp.modes_tau = 1;
        sp.D = sp.modes_kappa + 1;
        sp.npts = 2;
        double st2[6] = {k, 1e-12, tau, k, 1e-12, tau}, st1[4] = {k, tau, k, tau};
        sp.pts = malloc(sizeof st2);
        memcpy(sp.pts, general ? st2 : st1, general ? sizeof st2 : sizeof st1);
        cf_path_opts so;
        cf_path_opts_default(&so);
        so.self_gap = 0;
        so.recheck = 2;
        cf_path_check(&h, &sp, &so);
        char what[200];
        snprintf(what, sizeof what, "the crease's self-distance at kappa 5, tau %g equals the helix's closed form (%s)", tau,
                 general ? "the general pair search" : "the helix");
        if (general) check_rel(sp.samples[0].margin_self, want, 1e-8, what);
        else check_rel(sp.samples[0].margin_self, want, 1e-9, what);
        cf_path_clear(&sp);
      }
    /* a crossing thinner than any sample: with no gap (--gap-self 0) the straight path from
     * (5, 0.5) to (5, -0.47) meets the set where the crease touches itself only at tau = 0, a V of
     * the distance that no sample lands on; the segment test must still refuse it */
    for (int gi = 0; gi < 2; gi++) {
      cf_path sp;
      memset(&sp, 0, sizeof sp);
      sp.modes_kappa = sp.modes_tau = 1;
      sp.D = 2;
      sp.npts = 2;
      double pts2[4] = {5, 0.5, 5, -0.47};
      sp.pts = malloc(sizeof pts2);
      memcpy(sp.pts, pts2, sizeof pts2);
      cf_path_opts so;
      cf_path_opts_default(&so);
      so.self_gap = gi ? 1e-6 : 0;
      cf_path_check(&h, &sp, &so);
      check_true(!sp.verified && sp.fail_status == CF_ESELF && fabs(sp.fail_u - 0.5 / 0.97) < 0.01,
                 gi ? "a straight path through tau = 0 at kappa 5 fails the segment test with a gap of 1e-6, near tau = 0"
                    : "a straight path through tau = 0 at kappa 5 fails the segment test with no gap, near tau = 0");
      cf_path_clear(&sp);
    }
    cf_problem_clear(&h);
  }

  /* quasi-static actuation by the fold angle c = pi - 2 asin(kappa0/kappa) to (2, 0): the
   * least energy at each angle is tau = 0, kappa = 1/sin((pi - c)/2), the closed form */
  {
    cf_problem h;
    cf_diag hd;
    const char *qs[] = {"crease.folded.kappa=2", "crease.folded.tau=0"};
    load(&h, qs, 2);
    cf_path_opts_default(&o);
    o.progress = CF_PROGRESS_FOLD_ANGLE;
    o.progress_s = 0.7;
    check_int(cf_path_quasistatic(&h, &o, 16, &r, &hd), CF_OK, "quasi-static actuation runs");
    check_true(r.verified, "every actuation step reaches its angle under the constraints");
    double worst = 0, fworst = 0;
    for (long i = 1; i < r.nsamples; i++) {
      double c = r.samples[i].t, k = 1 / sin((3.14159265358979323846 - c) / 2);
      worst = fmax(worst, fabs(r.samples[i].E[2] - closed(k, 0)) / closed(k, 0));
      if (i > 1 && i + 1 < r.nsamples) {
        double c0 = r.samples[i - 1].t, c1 = r.samples[i + 1].t;
        double k0 = 1 / sin((3.14159265358979323846 - c0) / 2), k1 = 1 / sin((3.14159265358979323846 - c1) / 2);
        double f = (closed(k1, 0) - closed(k0, 0)) / (c1 - c0);
        fworst = fmax(fworst, fabs(r.samples[i].force - f) / fabs(f));
      }
    }
    printf("quasi-static: worst energy error %.3g, force error %.3g\n", worst, fworst);
    /* the optimiser stops at xtol 1e-6 relative in the state */
    check_abs(worst, 0, 1e-6, "each step's energy is the least at its angle (closed form, 1e-6)");
    check_abs(fworst, 0, 1e-4, "the force dE/dc matches the closed form's differences (1e-4)");
    cf_path_clear(&r);
    cf_problem_clear(&h);
  }

  /* an end state that is not a fold: reported, not optimised */
  const char *bad[] = {"crease.folded.kappa=1.2", "crease.folded.tau=1"};
  load(&p, bad, 2);
  cf_path_opts_default(&o);
  cf_status st = cf_path_optimize(&p, &o, &r, &d);
  check_int(st, CF_ECROSS, "an end state whose rulings cross is reported as such");
  check_true(strstr(d.msg, "end state") != NULL, "the message names the end state");
  cf_path_clear(&r);
  cf_problem_clear(&p);
  const char *bad2[] = {"crease.folded.kappa=0.5"};
  load(&p, bad2, 1);
  check_int(cf_path_optimize(&p, &o, &r, &d), CF_EKAPPA, "an end state with |kappa| < |kappa0| is reported");
  cf_path_clear(&r);
  o.algorithm = "LD_NOPE";
  cf_problem_clear(&p);
  load(&p, end, 2);
  check_int(cf_path_optimize(&p, &o, &r, &d), CF_EINVAL, "an unknown algorithm is refused");
  check_true(strstr(d.msg, "LD_NOPE") != NULL, "the message names the unknown algorithm");
  cf_path_clear(&r);
  cf_problem_clear(&p);
  return check_summary();
}
