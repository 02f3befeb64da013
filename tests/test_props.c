/* Properties of the energy where no closed form exists (and a few where one does): energy
 * >= 0, invariance under rigid motions, exact h^3 and modulus scaling, a reversed crease,
 * continuity across b -> 0, the tangent-surface limit, thickness profiles, design mode, the
 * approach to the flat state. */
#include "check.h"
#include "curvefold.h"
#include "scene.h"

#include <stdlib.h>
#include <string.h>

/* Re-associations of a few floating-point operations: exact in exact arithmetic. */
#define RTOL_EXACT 1e-14
/* Two quadratures of the same smooth integrand (rtol 1e-10 on the Q_n/Q_{n/2} estimate). */
#define RTOL_QUAD 1e-12

static const char *wavy =
    "material: {modulus: 1.0, thickness: 1.0}\n"
    "crease:\n"
    "  s: [0, 1.5]\n"
    "  reference: {kappa0: \"0.6 + 0.2*s\", start: [0, 0], heading_deg: 0}\n"
    "  folded: {kappa: \"1.5 + 0.3*sin(2*s)\", tau: \"0.4*cos(s)\"}\n"
    "tiles:\n"
    "  left:  {boundary: {constant: {length: 0.3}}}\n"
    "  right: {boundary: {constant: {length: 0.25}}}\n"
    "branch: A\n";

static const char *annulus =
    "crease:\n"
    "  s: [0, 1.5707963267948966]\n"
    "  reference: {kappa0: 1, start: [1, 0], heading_deg: 90}\n"
    "  folded: {kappa: 2, tau: 0.3}\n"
    "tiles:\n"
    "  left:  {boundary: {circle: {center: [0, 0], radius: 0.5}}}\n"
    "  right: {boundary: {circle: {center: [0, 0], radius: 1.5}}}\n";


int main(void)
{
  cf_energy e0, e1;
  char buf[8][200];

  /* energy >= 0 over random states (seeded LCG), or a documented domain status */
  unsigned long long seed = 12345;
  int ok = 0, domain = 0, bad = 0;
  for (int i = 0; i < 300; i++) {
    double r[4];
    for (int k = 0; k < 4; k++) {
      seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
      r[k] = (double)(seed >> 11) / 9007199254740992.0;
    }
    snprintf(buf[0], sizeof buf[0], "crease.folded.kappa=%.6f + %.6f*sin(2*s)", 0.5 + 2.5 * r[0], 0.6 * r[1] - 0.3);
    snprintf(buf[1], sizeof buf[1], "crease.folded.tau=%.6f*cos(s) + %.6f", 3 * r[2] - 1.5, r[3] - 0.5);
    snprintf(buf[2], sizeof buf[2], "branch=%s", i % 2 ? "A" : "B");
    const char *sets[3] = {buf[0], buf[1], buf[2]};
    cf_status st = scene_energy(wavy, sets, 3, 0, &e0);
    if (st == CF_OK) {
      ok++;
      if (!(e0.tile[0].energy >= 0 && e0.tile[1].energy >= 0 && isfinite(e0.total))) bad++;
    } else if (cf_status_is_domain(st)) {
      domain++;
      if (e0.total != 0) bad++;
    } else {
      bad++;
    }
  }
  printf("random states: %d feasible, %d not an isometric fold\n", ok, domain);
  check_int(bad, 0, "every random state has energy >= 0 or a domain status with no energy");
  check_true(ok > 50 && domain > 10, "the random states cover feasible and infeasible folds");

  /* rigid motions: rotate and translate the flat sheet (with its boundaries), and rotate the
   * folded crease's initial frame */
  scene_energy(annulus, NULL, 0, 0, &e0);
  {
    double phi = 0.7, dx = 2.5, dy = -1.25;
    snprintf(buf[0], sizeof buf[0], "crease.reference.start=[%.17g, %.17g]", cos(phi) + dx, sin(phi) + dy);
    snprintf(buf[1], sizeof buf[1], "crease.reference.heading_deg=%.17g", (phi + 1.5707963267948966) * 180 / 3.14159265358979323846);
    snprintf(buf[2], sizeof buf[2], "tiles.left.boundary.circle.center=[%.17g, %.17g]", dx, dy);
    snprintf(buf[3], sizeof buf[3], "tiles.right.boundary.circle.center=[%.17g, %.17g]", dx, dy);
    snprintf(buf[4], sizeof buf[4], "crease.folded.tangent=[0.3, 0.4, 0.5]");
    snprintf(buf[5], sizeof buf[5], "crease.folded.normal=[0.4, -0.3, 0]");
    snprintf(buf[6], sizeof buf[6], "crease.folded.kappa=2 + 0*s"); /* panels: vtilde varies in rounding */
    const char *sets[7] = {buf[0], buf[1], buf[2], buf[3], buf[4], buf[5], buf[6]};
    scene_energy(annulus, sets, 7, 0, &e1);
    check_rel(e1.tile[0].energy, e0.tile[0].energy, 1e-12, "a rigid motion leaves the left energy unchanged");
    check_rel(e1.tile[1].energy, e0.tile[1].energy, 1e-12, "a rigid motion leaves the right energy unchanged");
  }

  /* a rigid motion of the folded crease's initial frame moves the folded shape rigidly:
   * all distances between mesh vertices are unchanged (CVODES at rtol 1e-12 -> 1e-10) */
  {
    cf_problem p[2];
    cf_diag d;
    const char *mv[3] = {"crease.folded.tangent=[0.3, 0.4, 0.5]", "crease.folded.normal=[0.4, -0.3, 0]",
                         "crease.folded.start=[5, -3, 2]"};
    cf_problem_parse(wavy, strlen(wavy), "wavy", NULL, 0, &p[0], &d);
    cf_problem_parse(wavy, strlen(wavy), "wavy", mv, 3, &p[1], &d);
    cf_mesh m[2];
    for (int k = 0; k < 2; k++) {
      cf_plan *plan;
      cf_plan_alloc(&p[k], &plan);
      check_int(cf_mesh_build(plan, &p[k], 0, 8, 4, &m[k], NULL, NULL), CF_OK, "the folded mesh is built");
      cf_plan_free(plan);
    }
    double worst = 0, moved = 0;
    for (size_t i = 0; i < m[0].np; i++) {
      moved = fmax(moved, fabs(m[0].y[3 * i] - m[1].y[3 * i]));
      for (size_t j = i + 1; j < m[0].np; j++) {
        double d0 = 0, d1 = 0;
        for (int q = 0; q < 3; q++) {
          d0 += pow(m[0].y[3 * i + q] - m[0].y[3 * j + q], 2);
          d1 += pow(m[1].y[3 * i + q] - m[1].y[3 * j + q], 2);
        }
        worst = fmax(worst, fabs(sqrt(d0) - sqrt(d1)));
      }
    }
    check_true(moved > 1, "the moved frame really moves the shape");
    check_abs(worst, 0, 1e-10, "a rigid motion of the initial frame preserves every distance of the folded shape");
    for (int k = 0; k < 2; k++) {
      cf_mesh_clear(&m[k]);
      cf_problem_clear(&p[k]);
    }
  }

  /* exact scaling in h^3 and in the modulus; Young's modulus and Poisson's ratio */
  scene_energy(wavy, NULL, 0, 0, &e0);
  {
    const char *s1[] = {"material.thickness=2"};
    scene_energy(wavy, s1, 1, 0, &e1);
    check_rel(e1.total, 8 * e0.total, RTOL_EXACT, "doubling the thickness multiplies the energy by 8");
    const char *s2[] = {"material.modulus=3"};
    scene_energy(wavy, s2, 1, 0, &e1);
    check_rel(e1.total, 3 * e0.total, RTOL_EXACT, "tripling the modulus triples the energy");
    const char *s3[] = {"material={young: 2.0, poisson: 0.3}"};
    scene_energy(wavy, s3, 1, 0, &e1);
    check_rel(e1.total, 2.0 / (1 - 0.09) * e0.total, RTOL_EXACT, "Em = Young/(1 - nu^2)");
    const char *s4[] = {"tiles.right.thickness=0.5"};
    scene_energy(wavy, s4, 1, 0, &e1);
    check_rel(e1.tile[1].energy, e0.tile[1].energy / 8, RTOL_EXACT, "a per-tile thickness scales only its tile");
    check_rel(e1.tile[0].energy, e0.tile[0].energy, RTOL_EXACT, "the other tile is unchanged");
    const char *s5[] = {"tiles.left.thickness=0.5 + 0*s"};
    scene_energy(wavy, s5, 1, 0, &e1);
    check_rel(e1.tile[0].energy, e0.tile[0].energy / 8, RTOL_QUAD, "a constant profile h(s) equals the constant");
  }

  /* a thickness profile on the annulus: E = E(h=1) * int h^3 ds / (pi/2) */
  {
    const char *s1[] = {"crease.folded.tau=0"};
    scene_energy(annulus, s1, 1, 0, &e0);
    const char *s2[] = {"crease.folded.tau=0", "tiles.left.thickness=1 + 0.2*s"};
    scene_energy(annulus, s2, 2, 0, &e1);
    double I = (pow(1 + 0.1 * 3.14159265358979323846, 4) - 1) / 0.8;
    check_rel(e1.tile[0].energy, e0.tile[0].energy * I / 1.5707963267948966, 1e-12,
              "a profile h(s) = 1 + 0.2 s on the annulus matches int h^3 ds");
  }

  /* the reversed crease: s -> s1 + s2 - s, kappa -> -kappa, kappa0 -> -kappa0, tau kept,
   * started at the other end with the tangent reversed; left and right tiles swap */
  {
    cf_problem p;
    cf_diag d;
    cf_problem_parse(wavy, strlen(wavy), "wavy", NULL, 0, &p, &d);
    cf_refcrease *ref;
    cf_refcrease_alloc(&p.crease, 0, &ref);
    double x2[2], th2;
    cf_refcrease_eval(ref, 1.5, x2, &th2);
    cf_refcrease_free(ref);
    cf_problem_clear(&p);
    scene_energy(wavy, NULL, 0, 0, &e0);
    snprintf(buf[0], sizeof buf[0], "crease.reference={kappa0: \"-(0.6 + 0.2*(1.5 - s))\", start: [%.17g, %.17g], heading: %.17g}",
             x2[0], x2[1], th2 + 3.14159265358979323846);
    snprintf(buf[1], sizeof buf[1], "crease.folded.kappa=-(1.5 + 0.3*sin(2*(1.5 - s)))");
    snprintf(buf[2], sizeof buf[2], "crease.folded.tau=0.4*cos(1.5 - s)");
    snprintf(buf[3], sizeof buf[3], "tiles.left.boundary.constant.length=0.25");
    snprintf(buf[4], sizeof buf[4], "tiles.right.boundary.constant.length=0.3");
    const char *sets[5] = {buf[0], buf[1], buf[2], buf[3], buf[4]};
    cf_status st = scene_energy(wavy, sets, 5, 0, &e1);
    check_int(st, CF_OK, "the reversed crease folds");
    check_rel(e1.tile[0].energy, e0.tile[1].energy, RTOL_QUAD, "reversed crease: its left tile is the right tile");
    check_rel(e1.tile[1].energy, e0.tile[0].energy, RTOL_QUAD, "reversed crease: its right tile is the left tile");
  }

  /* continuity across b -> 0: L(a, b) -> v/|a|, smoothly and from both signs */
  {
    double L0, Lp, Lm;
    cf_ruling_length_integral(-0.8, 0.0, 1.0, 0.0, 0.4, &L0);
    check_rel(L0, 0.4 / 0.8, RTOL_EXACT, "L = vt/|a| at b = 0");
    for (double b = 1e-2; b >= 1e-14; b *= 1e-3) {
      cf_ruling_length_integral(-0.8, b, 1.0, 0.0, 0.4, &Lp);
      cf_ruling_length_integral(-0.8, -b, 1.0, 0.0, 0.4, &Lm);
      double want = fabs(log1p(-b * 0.4 / 0.8) / b); /* also exact here, |q| not tiny */
      if (b >= 1e-8) check_rel(Lp, want, RTOL_EXACT, "L by log1p for small b > 0");
      check_rel(Lp, L0, 2 * b, "L is continuous as b -> 0+ (first-order in b)");
      check_rel(Lm, L0, 2 * b, "L is continuous as b -> 0- (first-order in b)");
    }
    /* a straight reference crease with parallel rulings has b = 0 exactly; a tiny kappa0 is
     * within O(kappa0) of it */
    const char *s0[] = {"crease.reference.kappa0=0", "crease.folded.kappa=1.5", "crease.folded.tau=0.2"};
    scene_energy(wavy, s0, 3, 0, &e0);
    const char *sp[] = {"crease.reference.kappa0=1e-9", "crease.folded.kappa=1.5", "crease.folded.tau=0.2"};
    scene_energy(wavy, sp, 3, 0, &e1);
    check_rel(e1.total, e0.total, 1e-8, "the energy is continuous as kappa0 (and b) -> 0+");
    const char *sm[] = {"crease.reference.kappa0=-1e-9", "crease.folded.kappa=1.5", "crease.folded.tau=0.2"};
    scene_energy(wavy, sm, 3, 0, &e1);
    check_rel(e1.total, e0.total, 1e-8, "the energy is continuous as kappa0 (and b) -> 0-");
  }

  /* the tangent surface (paper A.2): a = 0 gives L = log(v2/v1)/|b|; from the crease, inf */
  {
    double L;
    cf_ruling_length_integral(0.0, 1.7, 1.0, 0.2, 0.9, &L);
    check_rel(L, log(0.9 / 0.2) / 1.7, RTOL_EXACT, "tangent surface: L = log(v2/v1)/|b|");
    cf_ruling_length_integral(0.0, -1.7, -1.0, 0.2, 0.9, &L);
    check_rel(L, log(0.9 / 0.2) / 1.7, RTOL_EXACT, "tangent surface, other side: L = log(v2/v1)/|b|");
    check_int(cf_ruling_length_integral(0.0, 1.7, 1.0, 0.0, 0.9, &L), CF_ETANGENT,
              "a tangent surface starting at the crease is reported, not integrated");
    check_int(cf_ruling_length_integral(-0.5, 1.0, 1.0, 0.0, 0.6, &L), CF_ECROSS,
              "1 + q <= 0 is reported as rulings crossing");
  }

  /* design mode: gamma(s) given equals folding mode with kappa0 = kappa sin(gamma) */
  {
    const char *sd[] = {"crease.reference={gamma: \"0.3 + 0.2*s\", start: [0, 0], heading_deg: 0}"};
    cf_status st = scene_energy(wavy, sd, 1, 0, &e0);
    check_int(st, CF_OK, "design mode evaluates");
    const char *sf[] = {"crease.reference.kappa0=(1.5 + 0.3*sin(2*s))*sin(0.3 + 0.2*s)"};
    scene_energy(wavy, sf, 1, 0, &e1);
    check_rel(e0.total, e1.total, 1e-11, "design mode (gamma given) equals folding mode with kappa0 = kappa sin gamma");
  }

  /* approaching the flat state: kappa = 1 + t -> kappa0 = 1 with tau = 0 */
  {
    for (double t = 1e-2; t >= 1e-8; t *= 1e-2) {
      /* the state is the double k = fl(1 + t); k - 1 is exact (Sterbenz), so K is accurate
       * and the closed form reduces to (c K/2) log(r1^2/r2^2) = (c K/2) log 9 */
      double k = 1 + t, K = (k - 1) * (k + 1), c = 1.5707963267948966 / 24;
      double want = c * K / 2 * log(9.0);
      snprintf(buf[0], sizeof buf[0], "crease.folded.kappa=1 + t");
      const char *sets[2] = {buf[0], "crease.folded.tau=0"};
      cf_status st = scene_energy(annulus, sets, 2, t, &e0);
      check_int(st, CF_OK, "a nearly flat state folds");
      check_rel(e0.total, want, 1e-10, "near the flat state the energy matches the closed form");
    }
    const char *sets[2] = {"crease.folded.kappa=1 + t", "crease.folded.tau=0"};
    check_int(scene_energy(annulus, sets, 2, 0.0, &e0), CF_EFLAT, "t = 0 is the flat state, reported as such");
  }
  /* an inflection of the folded crease with matching zeros (kappa, tau, kappa0 all vanish at
   * s = 1/2; rho1 = tau/kappa and rho2 = gamma'/kappa stay bounded): the integrand is smooth
   * through it (alpha = atan2(-cos g, -(rho1 + rho2)) is continuous), so the energy is additive
   * over a split at the inflection; without matching zeros the fold does not exist near it */
  {
    static const char *infl =
        "crease:\n"
        "  s: [0, 1]\n"
        "  reference: {kappa0: \"0.5*(s - 0.5)\", start: [0, 0], heading_deg: 0}\n"
        "  folded: {kappa: \"s - 0.5\", tau: \"0.3*(s - 0.5)\"}\n"
        "tiles:\n"
        "  left:  {boundary: {constant: {length: 0.2}}}\n"
        "  right: {boundary: {constant: {length: 0.2}}}\n";
    cf_energy whole, lo, mid, hi;
    check_int(scene_energy(infl, NULL, 0, 0, &whole), CF_OK, "a crease with a matching-zeros inflection folds");
    /* constant ruling lengths: the energy does not depend on where the reference crease lies,
     * so the pieces can start anywhere */
    const char *a[] = {"crease.s=[0, 0.45]"}, *b[] = {"crease.s=[0.45, 0.55]"}, *c[] = {"crease.s=[0.55, 1]"};
    scene_energy(infl, a, 1, 0, &lo);
    scene_energy(infl, b, 1, 0, &mid);
    scene_energy(infl, c, 1, 0, &hi);
    check_rel(lo.total + mid.total + hi.total, whole.total, 1e-12, "the energy is additive across the inflection");
    check_true(mid.status == CF_OK && mid.total > 0, "the piece containing the inflection has a finite energy");
    const char *nomatch[] = {"crease.reference.kappa0=0.5*(s - 0.5) + 0.01"};
    check_true(cf_status_is_domain(scene_energy(infl, nomatch, 1, 0, &lo)),
               "an inflection without matching zeros is not a fold (a domain status, no energy)");
    check_true(lo.total == 0, "and no energy is reported for it");
  }

  /* the three quadratures agree on a smooth crease within their error estimates */
  {
    cf_energy g, q, cv;
    scene_energy(wavy, NULL, 0, 0, &g);
    const char *sq[] = {"quadrature={method: adaptive, rtol: 1e-12}"};
    scene_energy(wavy, sq, 1, 0, &q);
    const char *sc[] = {"quadrature={method: cvodes, rtol: 1e-10}"};
    cf_status st = scene_energy(wavy, sc, 1, 0, &cv);
    check_int(st, CF_OK, "the CVODES quadrature evaluates");
    check_true(strcmp(cv.method, "cvodes quadrature") == 0, "the method is reported");
    check_abs(q.total, g.total, q.abserr + g.abserr + 1e-15, "GSL qag agrees with Gauss-Legendre within their estimates");
    check_abs(cv.total, g.total, cv.abserr, "the CVODES quadrature agrees with Gauss-Legendre within its estimate");
    check_true(fabs(cv.total - g.total) > 0, "the CVODES quadrature is a different computation (its error is not zero)");
  }

  /* stability: very large kappa and tau, and rulings about to cross (1 + q -> 0+, where the
   * energy grows like -log(1 + q)): the closed form of docs/THEORY.md 4 still holds */
  {
    const double ks[] = {50, 400}, taus[] = {20, 150};
    for (int i = 0; i < 2; i++) {
      snprintf(buf[0], sizeof buf[0], "crease.folded.kappa=%.17g", ks[i]);
      snprintf(buf[1], sizeof buf[1], "crease.folded.tau=%.17g", taus[i]);
      const char *sets[2] = {buf[0], buf[1]};
      cf_status st = scene_energy(annulus, sets, 2, 0, &e0);
      double k = ks[i], tau = taus[i], K = k * k + tau * tau - 1, c = 1.5707963267948966 / 24;
      double want = c * K / 2 * log((2.25 * K - tau * tau) / (0.25 * K - tau * tau));
      check_int(st, CF_OK, "a very large kappa and tau fold");
      check_rel(e0.total, want, 1e-11, "very large kappa and tau: the closed form to 1e-11");
    }
    /* (1 + q)^2 = (0.25 K - tau^2)/(kappa^2 - 1) = eps: tau^2 = (0.25 - eps)(kappa^2 - 1)/0.75 */
    for (double eps = 1e-2; eps >= 1e-10; eps *= 1e-2) {
      double k = 2, tau2 = (0.25 - eps) * (k * k - 1) / 0.75, tau = sqrt(tau2);
      snprintf(buf[0], sizeof buf[0], "crease.folded.tau=%.17g", tau);
      const char *sets[2] = {"crease.folded.kappa=2", buf[0]};
      cf_status st = scene_energy(annulus, sets, 2, 0, &e0);
      double K = k * k + tau * tau - 1, c = 1.5707963267948966 / 24;
      double want = c * K / 2 * (log((k * k - 1) / (0.25 * K - tau * tau)) + log((2.25 * K - tau * tau) / (k * k - 1)));
      check_int(st, CF_OK, "a state whose rulings nearly cross still folds");
      /* the closed form itself loses digits as 0.25 K - tau^2 cancels: 1e-16/(1 + q) */
      check_rel(e0.total, want, 1e-14 / eps + 1e-12, "rulings about to cross: the closed form");
      check_rel(e0.tile[0].margin_rulings, sqrt(eps), 1e-14 / eps + 1e-9,
                "the margin 1 + q reports how close the rulings are to crossing");
    }
  }
  return check_summary();
}
