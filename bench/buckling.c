/* Buckling patterns of a thin-walled cylinder (paper Sec. 7, Fig. "buckling"(c)): circle-group
 * structures (Algorithm 2) of n = 8 cells around whose crease is one period of the buckle edge
 * x = A sin(2 pi s), y = lambda s per cell, stacked 3/lambda times (the same height 3) for two
 * wavelengths lambda = 1 and 1/2; the amplitude A sweeps each family of patterns.  For each: the
 * shortening Delta L / L, the exact stored energy (tile by tile) and the paper's mid-line estimate
 * pi r Em h^3/12 int Lambda^2 dx, both in units of a = pi r Em h^3/12.  Writes DIR/buckling.csv
 * and DIR/buckling.png.
 *
 * Cones (Sec. 7): conformal structures of 8 cells around and 4 rings whose crease is a circle
 * (ring folds of circular frustums, apex heights 0.3, 0.6, 1.2 over a unit circle) or a circle
 * with 8 waves per cell (amplitude 0.02, apex height 0.6); the cut at r0 = 0.8 and the dilatation
 * eta sweeps the ring's second tile from nothing (a smooth cone) to the first's width (folded
 * flat): the shortening of the rolled-up cone and the exact energy (uniform sheet) in units of
 * Em h^3/24 -- at fixed tiles' slant the shortening is (for frustums) 1 - |l2 - l1|/(l1 + l2).
 * Writes DIR/cone.csv and DIR/cone.png.  Run: make buckling. */
#define _POSIX_C_SOURCE 200809L
#include "curvefold.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  const char *dir = argc > 1 ? argv[1] : "out/buckling";
  mkdir(dir, 0777); /* its parent exists (make creates out/) */
  char path[512], png[512];
  snprintf(path, sizeof path, "%s/buckling.csv", dir);
  snprintf(png, sizeof png, "%s/buckling.png", dir);
  FILE *f = fopen(path, "w");
  if (!f) {
    fprintf(stderr, "buckling: cannot write %s\n", path);
    return 1;
  }
  fprintf(f, "wavelength,amplitude,shortening,energy,midline,energy_over_a,midline_over_a,difference\n");
  const double lambdas[2] = {1.0, 0.5};
  int rows = 0;
  for (int oi = 0; oi < 2; oi++)
    for (int k = 1; k <= 24; k++) {
      double A = 0.01 * k;
      char ex[64], err[200], msg[300];
      snprintf(ex, sizeof ex, "%.17g*sin(2*pi*s)", A);
      cf_field *X, *Y;
      cf_field_expr(ex, "st", &X, err, sizeof err);
      char ey[64];
      snprintf(ey, sizeof ey, "%.17g*s", lambdas[oi]);
      cf_field_expr(ey, "st", &Y, err, sizeof err);
      cf_tcell c;
      cf_tcell_opts_default(&c);
      c.kind = CF_CELL_CIRCLE;
      c.s1 = 0, c.s2 = 1;
      c.p1[0] = 1, c.p1[1] = 0, c.p1[2] = 0;
      c.p2[0] = 0, c.p2[1] = 0, c.p2[2] = 1;
      c.t1[0] = cos(1.2), c.t1[1] = sin(1.2), c.t1[2] = 0;
      c.X = X, c.Y = Y;
      c.order = 8;
      c.a = c.b = 0.3 + 4 * A; /* the cut planes clear the crease */
      int stacks = (int)lround(3 / lambdas[oi]);
      c.thickness = 0.01;
      cf_buckling b;
      if (cf_tcell_build(&c, msg, sizeof msg) == CF_OK && cf_tcell_buckling(&c, stacks, &b) == CF_OK) {
        double a = 3.14159265358979323846 * b.radius * c.modulus * pow(c.thickness, 3) / 12;
        fprintf(f, "%g,%.6g,%.12g,%.12g,%.12g,%.12g,%.12g,%.6g\n", lambdas[oi], A, b.shortening, b.energy, b.midline, b.energy / a,
                b.midline / a, (b.midline - b.energy) / b.energy);
        rows++;
      } else {
        fprintf(stderr, "buckling: lambda = %g, A = %g: %s\n", lambdas[oi], A, msg);
      }
      cf_tcell_clear(&c);
      cf_field_free(X);
      cf_field_free(Y);
    }
  fclose(f);
  printf("wrote %s (%d patterns)\n", path, rows);
  /* cones */
  char cpath[512], cpng[512];
  snprintf(cpath, sizeof cpath, "%s/cone.csv", dir);
  snprintf(cpng, sizeof cpng, "%s/cone.png", dir);
  FILE *fc = fopen(cpath, "w");
  if (!fc) {
    fprintf(stderr, "buckling: cannot write %s\n", cpath);
    return 1;
  }
  fprintf(fc, "amplitude,apex_height,eta,half_angle,shortening,energy_over_k\n");
  int crows = 0;
  const double fam[4][2] = {{0, 0.3}, {0, 0.6}, {0, 1.2}, {0.02, 0.6}};
  for (int wv = 0; wv < 4; wv++)
    for (int k = 1; k <= 24; k++) {
      double Hh = fam[wv][1], A = fam[wv][0], eta = 1.25 + 0.01 * k;
      char ex[128], ey[128], err[200], msg[300];
      snprintf(ex, sizeof ex, "(1 + %.17g*sin(8*pi*s))*cos(pi*s/4)", A);
      snprintf(ey, sizeof ey, "(1 + %.17g*sin(8*pi*s))*sin(pi*s/4)", A);
      cf_field *X, *Y;
      cf_field_expr(ex, "st", &X, err, sizeof err);
      cf_field_expr(ey, "st", &Y, err, sizeof err);
      cf_tcell c;
      cf_tcell_opts_default(&c);
      c.kind = CF_CELL_CONFORMAL;
      c.s1 = 0, c.s2 = 1;
      c.p1[0] = 1, c.p2[1] = 1;
      c.X = X, c.Y = Y;
      c.apex[2] = Hh;
      c.b0[2] = 1;
      c.a = 0.8, c.eta = eta;
      c.thickness = 0.01;
      int cps[2] = {4, 8};
      cf_buckling b;
      if (cf_tcell_build(&c, msg, sizeof msg) == CF_OK && cf_tcell_cone(&c, cps, &b) == CF_OK) {
        double kk = c.modulus * pow(c.thickness, 3) / 24;
        fprintf(fc, "%g,%g,%g,%.12g,%.12g,%.12g\n", A, Hh, eta, b.half_angle, b.shortening, b.energy / kk);
        crows++;
      } else {
        fprintf(stderr, "buckling: cone A = %g, apex height %g: %s\n", A, Hh,
                c.n ? "the flat cells wrap past a full turn (the waves add angle)" : msg);
      }
      cf_tcell_clear(&c);
      cf_field_free(X);
      cf_field_free(Y);
    }
  fclose(fc);
  printf("wrote %s (%d patterns)\n", cpath, crows);
  FILE *g = popen("gnuplot 2>/dev/null", "w");
  if (!g) return 0;
  fprintf(g,
          "set terminal pngcairo size 1000,640 font ',11'\nset output '%s'\nset datafile separator ','\n"
          "set title 'buckled cylinder, 8 cells around, height 3: stored energy against shortening'\n"
          "set xlabel 'Delta L / L'\nset ylabel 'energy / a,  a = pi r Em h^3/12'\nset grid\nset key left top\n"
          "plot '%s' every ::1 using ($1==1?$3:NaN):6 with linespoints pt 7 lw 2 title 'wavelength 1 (3 periods), exact', "
          "'' every ::1 using ($1==1?$3:NaN):7 with lines dt 2 lw 2 title 'wavelength 1, mid-line estimate', "
          "'' every ::1 using ($1==0.5?$3:NaN):6 with linespoints pt 5 lw 2 title 'wavelength 1/2 (6 periods), exact', "
          "'' every ::1 using ($1==0.5?$3:NaN):7 with lines dt 2 lw 2 title 'wavelength 1/2, mid-line estimate'\nset output\n",
          png, path);
  if (pclose(g) == 0) printf("wrote %s\n", png);
  g = popen("gnuplot 2>/dev/null", "w");
  if (!g) return 0;
  fprintf(g,
          "set terminal pngcairo size 1000,640 font ',11'\nset output '%s'\nset datafile separator ','\n"
          "set title 'buckled cone (ring folds), 8 cells around, 4 rings: energy against shortening (eta sweeps)'\n"
          "set xlabel 'Delta L / L'\nset ylabel 'energy / (Em h^3/24)'\nset grid\nset key left top\nset logscale y\n"
          "plot '%s' every ::1 using ($1==0&&$2==0.3?$5:NaN):6 with linespoints pt 7 lw 2 title 'circle, apex height 0.3', "
          "'' every ::1 using ($1==0&&$2==0.6?$5:NaN):6 with linespoints pt 7 lw 2 title 'circle, apex height 0.6', "
          "'' every ::1 using ($1==0&&$2==1.2?$5:NaN):6 with linespoints pt 7 lw 2 title 'circle, apex height 1.2', "
          "'' every ::1 using ($1>0?$5:NaN):6 with linespoints pt 5 lw 2 title 'wavy (8 waves per cell), apex height 0.6'\nset output\n",
          cpng, cpath);
  if (pclose(g) == 0) printf("wrote %s\n", cpng);
  return 0;
}
