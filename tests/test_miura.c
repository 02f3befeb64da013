/* Curved Miura vertices (Theorem 5.1) built by reflections: the sheet closes around the vertex
 * (P1 ... Pn = I), both sectors place every crease alike and each crease stays in its plane, every
 * sector is isometric to the flat sheet, the sectors' exact energies add up to the closed form of
 * the whole cylinder and match the mesh's density integrated over each sector, the fold angles
 * follow from the planes, M/V 3:1, and bad vertices are refused with a message. */
#include "check.h"
#include "curvefold.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double PI = 3.141592653589793;

static void setup(cf_miura *m, const char *y, double tilt, const double dir[4], int adjust)
{
  char err[200];
  cf_miura_opts_default(m);
  cf_field_expr("s", "st", &m->X, err, sizeof err);
  cf_field_expr(y, "st", &m->Y, err, sizeof err);
  m->u1 = -1, m->u2 = 1, m->uv = 0, m->b = 1.2;
  m->axis[1] = -tilt, m->axis[2] = 1;
  m->ref[0] = 1;
  m->n = 4;
  m->use_dir = 1;
  for (int i = 0; i < 4; i++) m->dir[i] = dir[i];
  m->adjust = adjust;
  m->thickness = 0.01;
}

/* the vertex owns its directrix fields: cf_miura_destroy frees them (a leak fails under valgrind) */
static void release(cf_miura *m) { cf_miura_destroy(m); }

/* the energy of each sector from the mesh: the flat triangles' areas times the mean density */
static void mesh_energies(const cf_mesh *me, double E[])
{
  for (int j = 0; j < CF_MIURA_MAX; j++) E[j] = 0;
  for (size_t t = 0; t < me->nt; t++) {
    const int *v = &me->tri[3 * t];
    double ax = me->x[2 * v[1]] - me->x[2 * v[0]], ay = me->x[2 * v[1] + 1] - me->x[2 * v[0] + 1];
    double bx = me->x[2 * v[2]] - me->x[2 * v[0]], by = me->x[2 * v[2] + 1] - me->x[2 * v[0] + 1];
    E[me->tri_tile[t]] += 0.5 * fabs(ax * by - ay * bx) * (me->density[v[0]] + me->density[v[1]] + me->density[v[2]]) / 3;
  }
}

int main(void)
{
  char msg[500];
  const double dir[4] = {-0.6, 0.1, 0.6, 3.14};
  cf_miura m;
  setup(&m, "0.3*(1 - cos(s))", 0.3, dir, 3);
  cf_status st = cf_miura_build(&m, msg, sizeof msg);
  if (!check_int(st, CF_OK, "a curved Miura vertex of four creases is built, the fourth adjusted")) printf("  %s\n", msg);
  if (st == CF_OK) {
    cf_tcheck r;
    cf_miura_check(&m, &r);
    printf("closure %.3g position %.3g isometry %.3g energy %.17g; crease 4 at %.17g\n", m.closure, r.position, r.isometry,
           r.energy, m.dir[3]);
    check_abs(m.closure, 0, 1e-14, "the reflections' product is I around the vertex (1e-14)");
    double b[4][3], res;
    for (int k = 0; k < 4; k++) memcpy(b[k], m.binormal[m.order[k]], sizeof b[k]);
    check_int(cf_miura_vertex(4, (const double(*)[3])b, &res, msg, sizeof msg), CF_OK, "Theorem 5.1 evaluates");
    check_abs(res, 0, 1e-14, "Theorem 5.1: P1 P2 P3 P4 = I for the folded creases' binormals (1e-14)");
    check_abs(r.position, 0, 1e-13, "both sectors place every crease at the same points (1e-13)");
    check_abs(r.isometry, 0, 1e-9, "every sector is isometric to the flat sheet (1e-9, Richardson on the chords)");
    /* each folded crease stays in its plane: (y - V).b = 0 */
    double off = 0;
    for (size_t k = 0; k < m.np; k += 17)
      for (int a = 0; a < 4; a++) {
        int j = m.order[a];
        if ((m.side[j] > 0) != (k >= m.kv)) continue;
        double p[3], y[3], w = m.w[4 * k + (size_t)j];
        for (int i = 0; i < 3; i++) p[i] = m.c[3 * k + i] + w * m.e[i];
        cf_isometry_apply(&m.M[a], p, y);
        double d = 0;
        for (int i = 0; i < 3; i++) d += (y[i] - m.vertex[i]) * m.binormal[j][i];
        off = fmax(off, fabs(d));
      }
    check_abs(off, 0, 1e-13, "every folded crease lies in its plane (planar creases, 1e-13)");
    /* the total is the whole cylinder's: (Em h^3/24) 2b int kappa^2 |c'| du, kappa = y''/(1 + y'^2)^(3/2),
     * by an independent composite Simpson rule on 200000 steps (error ~1e-20) */
    double I = 0;
    const int NN = 200000;
    for (int k = 0; k <= NN; k++) {
      double u = -1 + 2.0 * k / NN, y1 = 0.3 * sin(u), y2 = 0.3 * cos(u), sp = sqrt(1 + y1 * y1), kap = y2 / (sp * sp * sp);
      I += (k == 0 || k == NN ? 1 : (k % 2 ? 4 : 2)) * kap * kap * sp;
    }
    I *= 2.0 / NN / 3;
    double want = pow(0.01, 3) / 24 * 2 * 1.2 * I;
    check_rel(r.energy, want, 1e-12, "the sectors' energies add up to the whole cylinder's closed form (1e-12)");
    /* each sector's exact energy against the mesh (the flat triangles' areas, O(h^2)) */
    cf_mesh me;
    check_int(cf_miura_mesh(&m, 1024, 16, 1, &me), CF_OK, "the vertex's mesh is built");
    double E[CF_MIURA_MAX];
    mesh_energies(&me, E);
    for (int k = 0; k < 4; k++) {
      char what[160];
      snprintf(what, sizeof what, "sector %d: the exact energy = the mesh's density integrated over it (1e-4, the mesh)", k + 1);
      check_rel(E[k], m.energy[k], 1e-4, what);
    }
    /* the mesh's crease rows: adjacent sectors share their vertices (flat bit for bit, folded 1e-13) */
    cf_mesh_clear(&me);
    /* the fold at the first crease counterclockwise: the bottom sector stays, the next is its mirror
     * image, so the fold angle is pi - 2 asin |N.q| */
    {
      int j = m.order[0];
      double N[3] = {0, 0, 0}, q[3];
      /* N = c'(uv)/|c'| x e with c' = (1, 0, 0), e = (0, 0, 1) */
      N[1] = -1;
      /* the plane's normal before folding: M_0 = Refl(q) maps b = q */
      for (int i = 0; i < 3; i++) q[i] = m.binormal[j][i];
      double nq = fabs(N[0] * q[0] + N[1] * q[1] + N[2] * q[2]);
      check_rel(m.fold[j], PI - 2 * asin(nq), 1e-12, "the first crease's fold angle is pi - 2 asin|N.q| (a mirror image, 1e-12)");
    }
    int nv = 0;
    for (int j = 0; j < 4; j++) nv += m.valley[j];
    check_true(nv == 3 || nv == 1, "the vertex folds 3:1 (mountains : valleys), as a degree-4 vertex must");
    check_true(m.dir[3] > 3.0 && m.dir[3] < 3.1, "the adjusted crease kept its place, between its neighbours (near its guess)");
  }
  /* a column of cells along the rulings: gen = M_top (. + 2b e) carries the edge w = -b onto
   * w = b; the mesh's copies share that edge; the energy is the copies' */
  if (st == CF_OK) {
    m.copies = 3;
    cf_tcheck rc;
    cf_miura_check(&m, &rc);
    check_abs(rc.stack_position, 0, 1e-13, "column: gen maps the sheet's edge w = -b onto its edge w = b (1e-13)");
    double Es = 0;
    for (int k = 0; k < 4; k++) Es += m.energy[k];
    check_rel(rc.energy, 3 * Es, 1e-15, "column: three cells store three times the cell's energy");
    cf_mesh me;
    check_int(cf_miura_mesh(&m, 64, 8, 3, &me), CF_OK, "column: the mesh of three cells is built");
    /* every vertex of copy 1's bottom edge (flat w = 2b - b = b) coincides with copy 0's top edge */
    double worst = 0, fl = 0;
    int found = 0;
    for (size_t i = 0; i < me.np; i++) {
      if (me.x[2 * i + 1] != m.b) continue;
      for (size_t j = 0; j < me.np; j++)
        if (j != i && me.x[2 * j] == me.x[2 * i] && fabs(me.x[2 * j + 1] - m.b) < 1e-15) {
          for (int a = 0; a < 3; a++) worst = fmax(worst, fabs(me.y[3 * i + a] - me.y[3 * j + a]));
          found++;
        }
      fl = fmax(fl, 0);
    }
    check_true(found > 0, "column: the copies' shared edge is found in the mesh");
    check_abs(worst, 0, 1e-12, "column: neighbouring copies meet at the shared edge (1e-12)");
    double Q[9];
    memcpy(Q, m.gen.Q, sizeof Q);
    double det = Q[0] * (Q[4] * Q[8] - Q[5] * Q[7]) - Q[1] * (Q[3] * Q[8] - Q[5] * Q[6]) + Q[2] * (Q[3] * Q[7] - Q[4] * Q[6]);
    check_rel(det, -1, 1e-12, "column: a 3:1 vertex's top sector is folded by an odd number of reflections (gen improper)");
    cf_mesh_clear(&me);
    m.copies = 1;
  }
  double adj = m.dir[3];
  release(&m);
  /* without the adjustment a guessed direction does not close */
  setup(&m, "0.3*(1 - cos(s))", 0.3, dir, -1);
  check_int(cf_miura_build(&m, msg, sizeof msg), CF_EINVAL, "a vertex whose reflections do not close is refused");
  check_true(strstr(msg, "Theorem 5.1") != NULL && strstr(msg, "mod pi") != NULL, "with the alternating angle sum it misses by");
  release(&m);
  double d2[4] = {-0.6, 0.1, 0.6, adj};
  setup(&m, "0.3*(1 - cos(s))", 0.3, d2, -1);
  check_int(cf_miura_build(&m, msg, sizeof msg), CF_OK, "the adjusted direction given as such closes the sheet");
  check_abs(m.closure, 0, 1e-13, "to 1e-13");
  release(&m);
  /* a circular directrix (radius 2): every sector's energy is (Em h^3/24)/R^2 times its flat area;
   * the four areas add to the sheet's 2b x (arc length) */
  {
    double dc[4] = {-0.6, 0.1, 0.6, 3.14};
    setup(&m, "2 - sqrt(4 - s*s)", 0.3, dc, 3);
    m.b = 2;
    st = cf_miura_build(&m, msg, sizeof msg);
    if (!check_int(st, CF_OK, "a vertex on a circular cylinder is built")) printf("  %s\n", msg);
    if (st == CF_OK) {
      double tot = 0, k0 = pow(0.01, 3) / 24 / 4;
      for (int k = 0; k < 4; k++) tot += m.energy[k];
      double arc = 2 * 2 * asin(0.5); /* the arc of radius 2 over x in [-1, 1] */
      check_rel(tot, k0 * 2 * 2 * arc, 1e-12, "circular cylinder: the total is (Em h^3/24)/R^2 x 2b x arc (1e-12)");
      cf_mesh me;
      cf_miura_mesh(&m, 1024, 16, 1, &me);
      double A[CF_MIURA_MAX];
      for (size_t i = 0; i < me.np; i++) me.density[i] = 1; /* areas */
      mesh_energies(&me, A);
      for (int k = 0; k < 4; k++) {
        char what[160];
        snprintf(what, sizeof what, "circular cylinder, sector %d: energy = (Em h^3/24)/R^2 x its flat area (1e-5, the mesh's area)", k + 1);
        check_rel(m.energy[k], k0 * A[k], 1e-5, what);
      }
      cf_mesh_clear(&me);
    }
    release(&m);
  }
  /* bad vertices */
  setup(&m, "0.3*(1 - cos(s))", 0.3, dir, 3);
  m.n = 3;
  check_int(cf_miura_build(&m, msg, sizeof msg), CF_EINVAL, "an odd number of creases is refused");
  check_true(strstr(msg, "even") != NULL, "with Theorem 5.1's reason");
  m.n = 4;
  m.dir[1] = PI / 2;
  check_int(cf_miura_build(&m, msg, sizeof msg), CF_EINVAL, "a crease along the ruling is refused");
  check_true(strstr(msg, "along the ruling") != NULL, "with the crease named");
  m.dir[1] = 0.1;
  m.axis[1] = 1, m.axis[2] = 0; /* along the sheet's normal at the vertex: fine; into the tangent plane: not */
  m.axis[0] = 1, m.axis[1] = 0;
  check_int(cf_miura_build(&m, msg, sizeof msg), CF_EINVAL, "an axis in the sheet's tangent plane is refused (no fold)");
  m.axis[0] = 0, m.axis[1] = -0.3, m.axis[2] = 1;
  m.b = 0.05;
  check_int(cf_miura_build(&m, msg, sizeof msg), CF_EINVAL, "a crease that leaves the sheet through its edge is refused");
  check_true(strstr(msg, "leaves the sheet") != NULL && strstr(msg, "at u=") != NULL, "with the u where it leaves");
  release(&m);
  /* the crossing test on a vertex: its sectors do not cross; a sector's block moved centroid
   * onto another's is found crossing it (cf_mesh_block_patches names each triangle's block) */
  {
    cf_miura mc;
    setup(&mc, "0.3*(1 - cos(s))", 0.3, dir, 3);
    if (cf_miura_build(&mc, msg, sizeof msg) == CF_OK) {
      int hit = 1;
      double where[3];
      check_int(cf_miura_cross(&mc, &hit, where), CF_OK, "the vertex's crossing test runs");
      check_int(hit, 0, "the 3:1 vertex's sectors do not cross in space");
      cf_mesh me;
      if (cf_miura_mesh(&mc, 32, 4, 1, &me) == CF_OK) {
        int *patch = malloc(me.nt * sizeof *patch), pair[2] = {-1, -1}, okp = 1;
        cf_mesh_block_patches(&me, patch);
        for (size_t t = 0; t < me.nt; t++)
          for (int k = 0; k < 3; k++) {
            size_t v = (size_t)me.tri[3 * t + k], b0 = me.blk[3 * (size_t)patch[t]];
            okp &= v >= b0 && v < b0 + me.blk[3 * (size_t)patch[t] + 1] * me.blk[3 * (size_t)patch[t] + 2];
          }
        check_true(okp, "every triangle's block holds its three vertices");
        cf_mesh_self_cross(&me, patch, 1e-9, 1, &hit, pair, where);
        check_int(hit, 0, "the vertex's mesh does not cross itself");
        /* the largest block moved onto the next one, centroid on centroid */
        size_t big = 0;
        for (size_t b = 1; b < me.nblock; b++)
          if (me.blk[3 * b + 1] * me.blk[3 * b + 2] > me.blk[3 * big + 1] * me.blk[3 * big + 2]) big = b;
        size_t other = big + 1 < me.nblock ? big + 1 : big - 1;
        double c0[3] = {0, 0, 0}, c1[3] = {0, 0, 0};
        size_t n0 = me.blk[3 * big + 1] * me.blk[3 * big + 2], n1 = me.blk[3 * other + 1] * me.blk[3 * other + 2];
        for (size_t v = 0; v < n0; v++)
          for (int k = 0; k < 3; k++) c0[k] += me.y[3 * (me.blk[3 * big] + v) + k] / n0;
        for (size_t v = 0; v < n1; v++)
          for (int k = 0; k < 3; k++) c1[k] += me.y[3 * (me.blk[3 * other] + v) + k] / n1;
        for (size_t v = 0; v < n0; v++)
          for (int k = 0; k < 3; k++) me.y[3 * (me.blk[3 * big] + v) + k] += c1[k] - c0[k];
        cf_mesh_self_cross(&me, patch, 1e-9, 1, &hit, pair, where);
        check_true(hit && (pair[0] == (int)big || pair[1] == (int)big), "a sector's block moved onto another (centroid on centroid, folded at another angle) is found crossing");
        free(patch);
        cf_mesh_clear(&me);
      }
    }
    release(&mc);
  }
  return check_summary();
}
