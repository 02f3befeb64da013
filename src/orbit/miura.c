/* Curved Miura vertices (paper Sec. 5, Theorem 5.1): n curved creases meeting at one point.
 *
 * The construction (planar creases, by reflections).  Tile A's folded shape is a generalised
 * cylinder D = {c(u) + w e} over a planar directrix c (e = the rulings, normal to c's plane); the
 * vertex V = c(uv).  Crease i is the curve where D meets the plane Q_i through V of normal
 * q_i = cos(a_i) r + sin(a_i) (l x r), all planes holding the line L through V along l; on the flat
 * sheet (the development of D: sigma = arc length of c, w) it is w_i(u) = q_i.(V - c(u))/(q_i.e),
 * taken on one side of V (u > uv or u < uv).  Ordered counterclockwise around V on the flat sheet
 * (o_0 .. o_(n-1)), the creases bound n sectors; sector j lies between o_j and o_(j+1) (sector n-1
 * from o_(n-1) to o_0 holds the downward ruling and stays D).  Folding sector j is the map
 * M_j = Refl(Q_o0) Refl(Q_o1) ... Refl(Q_oj): crossing crease o_j reflects the sheet beyond it in
 * that crease's plane as already placed, which is the planar crease's rule (t2 = -P t1: the tiles
 * are mirror images in the osculating plane, the fold of Theorem 3.1).  The sheet closes around V
 * when M_(n-2) Refl(Q_o(n-1)) = I: Refl(Q_o0) ... Refl(Q_o(n-1)) = I, which is Theorem 5.1's
 * P_1 P_2 ... P_n = I for the folded creases' binormals (n even; for a pencil of planes it reads
 * a_o0 - a_o1 + a_o2 - ... - a_o(n-1) = 0 mod pi).
 *
 * Energies, exactly: every sector is a piece of the cylinder D moved rigidly, Lambda = |kappa_c(u)|,
 * so E_j = (Em h^3/24) int kappa_c^2 |c'| width_j(u) du with width_j the length of the ruling at u
 * inside sector j (between two creases or a crease and the sheet's edge |w| = b): composite Simpson
 * on each side of V (the widths have a kink there), O(h^4) on 4096 steps. */
#include "orbit/orbit.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NSTEP 4096


void cf_miura_opts_default(cf_miura *m)
{
  memset(m, 0, sizeof *m);
  m->p1[0] = 1, m->p2[1] = 1;
  m->u1 = -1, m->u2 = 1, m->uv = 0, m->b = 1;
  m->modulus = 1, m->thickness = 1;
  m->adjust = -1;
  m->copies = 1;
  m->lcopies[0] = m->lcopies[1] = 1;
  m->lfit[0] = m->lfit[1] = m->lfit[2] = -1;
  for (int k = 0; k < CF_MIURA_MAX; k++) m->lscale[k] = 1;
  m->lbscale = 1;
}

void cf_miura_clear(cf_miura *m)
{
  free(m->u);
  free(m->sig);
  free(m->c);
  free(m->kap);
  free(m->speed);
  free(m->w);
  m->u = m->sig = m->c = m->kap = m->speed = m->w = NULL;
  m->np = 0;
  /* the ruling loops' arrays (src/orbit/loops.c) */
  free(m->ly), free(m->lN), free(m->lx), free(m->lth), free(m->lc), free(m->lbeta), free(m->lG), free(m->lsig);
  free(m->lkap);
  m->ly = m->lN = m->lx = m->lth = m->lc = m->lbeta = m->lG = m->lsig = m->lkap = NULL;
}

void cf_miura_destroy(cf_miura *m)
{
  cf_field_free(m->X);
  cf_field_free(m->Y);
  m->X = m->Y = NULL;
  for (int k = 0; k < CF_MIURA_MAX; k++) {
    cf_field_free(m->speedf[k]);
    cf_field_free(m->flatk[k]);
    m->speedf[k] = m->flatk[k] = NULL;
  }
  cf_field_free(m->bend);
  cf_field_free(m->foldf);
  m->bend = m->foldf = NULL;
  cf_miura_clear(m);
}

/* sector j's thickness: its own (vertex.thickness) or the material's; (Em h^3/24) */
static double sector_h(const cf_miura *m, int j) { return m->hsec[j] > 0 ? m->hsec[j] : m->thickness; }
static double sector_scale(const cf_miura *m, int j)
{
  double h = sector_h(m, j);
  return m->modulus * h * h * h / 24.0;
}

/* the reflection in the plane through V with unit normal q, as (Q|c) */
static void reflection(const double q[3], const double V[3], cf_isometry *g)
{
  double qv = cf_dot3(q, V);
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) g->Q[3 * i + j] = (i == j) - 2 * q[i] * q[j];
    g->c[i] = 2 * qv * q[i];
  }
}

static double det3(const double *Q)
{
  return Q[0] * (Q[4] * Q[8] - Q[5] * Q[7]) - Q[1] * (Q[3] * Q[8] - Q[5] * Q[6]) + Q[2] * (Q[3] * Q[7] - Q[4] * Q[6]);
}

/* the directrix and its derivatives at u */
static void directrix(const cf_miura *m, const double p1[3], const double p2[3], double u, double c[3], double d1[3],
                      double d2[3])
{
  cf_planar_jet(m->X, m->Y, m->origin, p1, p2, u, m->t, c, d1, d2);
}

/* the intervals of the ruling at grid point k among the sectors: bounds lo[j], hi[j] per sector
 * (width 0 where a sector does not reach this ruling) */
void cf_miura_intervals(const cf_miura *m, size_t k, double lo[], double hi[])
{
  int n = m->n, right = m->u[k] >= m->uv;
  for (int j = 0; j < n; j++) lo[j] = hi[j] = 0;
  /* the creases on this side in counterclockwise order (right: upwards, left: downwards) */
  int idx[CF_MIURA_MAX], cnt = 0, pos[CF_MIURA_MAX];
  for (int j = 0; j < n; j++)
    if ((m->side[m->order[j]] > 0) == right) pos[cnt] = j, idx[cnt++] = m->order[j];
  double prev = right ? -m->b : m->b;
  int sec = right ? n - 1 : (cnt ? (pos[0] - 1 + n) % n : n - 1);
  for (int q = 0; q <= cnt; q++) {
    double next = q < cnt ? m->w[(size_t)n * k + (size_t)idx[q]] : (right ? m->b : -m->b);
    double a = fmin(prev, next), bb = fmax(prev, next);
    if (bb - a > hi[sec] - lo[sec]) lo[sec] = a, hi[sec] = bb;
    if (q < cnt) sec = pos[q];
    prev = next;
  }
}

/* the frame a planar build works in: the directrix's plane axes p1, p2 and the rulings e; the
 * crease planes' common line l, the angle reference r across it and l x r; at the vertex V, c'(uv)
 * (dV), the unit tangent T and the sheet's normal N = T x e; the crease planes' unit normals q */
typedef struct {
  double p1[3], p2[3], e[3], l[3], r[3], lr[3];
  double V[3], dV[3], ddV[3], T[3], N[3];
  double q[CF_MIURA_MAX][3];
} pframe;

/* the vertex's own numbers: an even number of creases, a directrix on u1 < uv < u2, a half-width */
static cf_status planar_inputs(const cf_miura *m, char *msg, size_t len)
{
  int n = m->n;
  if (n < 2 || n > CF_MIURA_MAX || n % 2) {
    if (msg) snprintf(msg, len, "%d creases at a vertex; expected an even number 2..%d (Theorem 5.1: P1 ... Pn = I "
                      "holds only for even n)", n, CF_MIURA_MAX);
    return CF_EINVAL;
  }
  if (!m->X || !m->Y || !(m->u1 < m->uv) || !(m->uv < m->u2) || !(m->b > 0)) {
    if (msg) snprintf(msg, len, "a Miura vertex needs the directrix X(u), Y(u), u1 < uv < u2 and a half-width b > 0");
    return CF_EINVAL;
  }
  return CF_OK;
}

/* the directrix's plane (orthonormal axes) and the rulings e; the axis l and the reference r made
 * orthonormal to it, and l x r */
static cf_status axis_frame(const cf_miura *m, pframe *f, char *msg, size_t len)
{
  if (cf_plane_axes(m->p1, m->p2, f->p1, f->p2, f->e, "directrix", msg, len) != CF_OK) return CF_EINVAL;
  double nl = cf_norm3(m->axis);
  if (!(nl > 0)) {
    if (msg) snprintf(msg, len, "the crease planes' common line (axis) is zero");
    return CF_EINVAL;
  }
  for (int i = 0; i < 3; i++) f->l[i] = m->axis[i] / nl;
  double rl = cf_dot3(m->ref, f->l);
  for (int i = 0; i < 3; i++) f->r[i] = m->ref[i] - rl * f->l[i];
  double nr = cf_norm3(f->r);
  if (!(nr > 1e-12)) {
    if (msg) snprintf(msg, len, "the angle reference is zero or along the axis; expected a direction across it");
    return CF_EINVAL;
  }
  for (int i = 0; i < 3; i++) f->r[i] /= nr;
  cf_cross3(f->l, f->r, f->lr);
  return CF_OK;
}

/* the vertex V = c(uv), the tangent T and the normal N there; the axis must leave the sheet */
static cf_status vertex_frame(const cf_miura *m, pframe *f, char *msg, size_t len)
{
  directrix(m, f->p1, f->p2, m->uv, f->V, f->dV, f->ddV);
  double nd = cf_norm3(f->dV);
  if (!(nd > 1e-12)) {
    if (msg) snprintf(msg, len, "the directrix stops at the vertex u=%.17g (|c'| = 0)", m->uv);
    return CF_EINVAL;
  }
  for (int i = 0; i < 3; i++) f->T[i] = f->dV[i] / nd;
  cf_cross3(f->T, f->e, f->N);
  if (!(fabs(cf_dot3(f->l, f->N)) > 1e-9)) {
    if (msg) snprintf(msg, len, "the axis lies in the sheet's tangent plane at the vertex: every crease plane would be that "
                      "plane (no fold); expected an axis that leaves the sheet");
    return CF_EINVAL;
  }
  return CF_OK;
}

/* a crease given by its direction at V on the flat sheet: d = cos(dir) T + sin(dir) e; its plane
 * holds the axis and d, q = l x d, at the angle atan2(q.(l x r), q.r) about the axis */
static cf_status dir_angles(cf_miura *m, const pframe *f, char *msg, size_t len)
{
  for (int j = 0; j < m->n; j++) {
    double d[3], qq[3];
    for (int i = 0; i < 3; i++) d[i] = cos(m->dir[j]) * f->T[i] + sin(m->dir[j]) * f->e[i];
    cf_cross3(f->l, d, qq);
    double nq = cf_norm3(qq);
    if (!(nq > 1e-9)) {
      if (msg) snprintf(msg, len, "crease %d leaves the vertex along the axis: its plane is not determined", j + 1);
      return CF_EINVAL;
    }
    m->angle[j] = atan2(cf_dot3(qq, f->lr), cf_dot3(qq, f->r));
    double cd = cos(m->dir[j]);
    if (!(fabs(cd) > 1e-9)) {
      if (msg) snprintf(msg, len, "crease %d leaves the vertex along the ruling (direction %.9g rad); expected a crease "
                        "across the rulings", j + 1, m->dir[j]);
      return CF_EINVAL;
    }
    m->side[j] = cd > 0 ? 1 : -1;
  }
  return CF_OK;
}

/* the creases' counterclockwise order by their guessed directions: key[j] in [-pi/2, 3 pi/2), ord
 * the creases by ascending key (insertion sort) */
static void dir_order(const cf_miura *m, double key[], int ord[])
{
  int n = m->n, cnt = 0;
  for (int j = 0; j < n; j++) {
    double th = atan2(sin(m->dir[j]), cos(m->dir[j])); /* (-pi, pi]; counterclockwise from -pi/2 */
    key[j] = th < -CF_PI / 2 ? th + 2 * CF_PI : th;
  }
  for (int j = 0; j < n; j++) ord[cnt++] = j;
  for (int a = 1; a < n; a++)
    for (int c2 = a; c2 > 0 && key[ord[c2]] < key[ord[c2 - 1]]; c2--) {
      int tmp = ord[c2];
      ord[c2] = ord[c2 - 1];
      ord[c2 - 1] = tmp;
    }
}

/* the adjusted crease: its place in the counterclockwise order as its guess gives it, then the
 * plane angle that closes the sheet, and that plane's line in the tangent plane (the half nearest
 * the guess), which must keep that place */
static cf_status adjust_crease(cf_miura *m, const pframe *f, char *msg, size_t len)
{
  int n = m->n, ord[CF_MIURA_MAX], pos = -1;
  double key[CF_MIURA_MAX];
  dir_order(m, key, ord);
  double S = 0;
  for (int a = 0; a < n; a++) {
    if (ord[a] == m->adjust) pos = a;
    else S += (a % 2 ? -1 : 1) * m->angle[ord[a]];
  }
  double as = -(pos % 2 ? -1 : 1) * S, qs[3], dl[3];
  for (int i = 0; i < 3; i++) qs[i] = cos(as) * f->r[i] + sin(as) * f->lr[i];
  cf_cross3(qs, f->N, dl);
  double th1 = atan2(cf_dot3(dl, f->e), cf_dot3(dl, f->T)), th2 = atan2(-cf_dot3(dl, f->e), -cf_dot3(dl, f->T));
  double g = m->dir[m->adjust];
  double d1 = fabs(remainder(th1 - g, 2 * CF_PI)), d2 = fabs(remainder(th2 - g, 2 * CF_PI));
  double newdir = d1 < d2 ? th1 : th2;
  /* the same place in the order: between its neighbours' directions */
  double kn = atan2(sin(newdir), cos(newdir));
  kn = kn < -CF_PI / 2 ? kn + 2 * CF_PI : kn;
  double lo = pos > 0 ? key[ord[pos - 1]] : -CF_PI / 2, hi = pos + 1 < n ? key[ord[pos + 1]] : 1.5 * CF_PI;
  if (!(kn > lo && kn < hi)) {
    if (msg) snprintf(msg, len, "no direction of crease %d between its neighbours closes the sheet around the vertex "
                      "(Theorem 5.1 asks for %.9g rad on the flat sheet); expected another guess or other creases",
                      m->adjust + 1, newdir);
    return CF_EINVAL;
  }
  m->dir[m->adjust] = newdir;
  return CF_OK;
}

/* creases given by their directions: their plane angles and sides, once more after the adjusted
 * crease (if any) takes the direction that closes the sheet */
static cf_status crease_dirs(cf_miura *m, const pframe *f, char *msg, size_t len)
{
  if (!m->use_dir) return CF_OK;
  cf_status st = dir_angles(m, f, msg, len);
  if (st != CF_OK || m->adjust < 0) return st;
  if ((st = adjust_crease(m, f, msg, len)) != CF_OK) return st;
  return dir_angles(m, f, msg, len);
}

/* the crease planes' normals q_j = cos(a_j) r + sin(a_j) (l x r); each plane cuts the rulings and
 * each crease lies on one side of V */
static cf_status crease_normals(const cf_miura *m, pframe *f, char *msg, size_t len)
{
  for (int j = 0; j < m->n; j++) {
    for (int i = 0; i < 3; i++) f->q[j][i] = cos(m->angle[j]) * f->r[i] + sin(m->angle[j]) * f->lr[i];
    if (!(fabs(cf_dot3(f->q[j], f->e)) > 1e-9)) {
      if (msg) snprintf(msg, len, "crease %d's plane holds the rulings (its normal is across e); expected a plane that "
                        "cuts the rulings", j + 1);
      return CF_EINVAL;
    }
    if (m->side[j] != 1 && m->side[j] != -1) {
      if (msg) snprintf(msg, len, "crease %d: side %d; expected +1 (u > uv) or -1 (u < uv)", j + 1, m->side[j]);
      return CF_EINVAL;
    }
  }
  return CF_OK;
}

/* the grid's arrays for np points (m's old ones released) */
static cf_status alloc_grid(cf_miura *m, size_t np)
{
  int n = m->n;
  cf_miura_clear(m);
  m->u = malloc(np * sizeof *m->u);
  m->sig = malloc(np * sizeof *m->sig);
  m->c = malloc(3 * np * sizeof *m->c);
  m->kap = malloc(np * sizeof *m->kap);
  m->speed = malloc(np * sizeof *m->speed);
  m->w = malloc((size_t)n * np * sizeof *m->w);
  if (!m->u || !m->sig || !m->c || !m->kap || !m->speed || !m->w) return CF_ENOMEM;
  m->np = np;
  return CF_OK;
}

/* the grid: uv a node, an even number of steps on each side (multiples of 4 on both sides:
 * Simpson's rule there and on every other point, the error estimate); at every point the
 * directrix, its speed, its curvature about e and the creases' w */
static cf_status sample_grid(cf_miura *m, const pframe *f, char *msg, size_t len)
{
  int n = m->n;
  int NL = 4 * (int)lround(0.25 * NSTEP * (m->uv - m->u1) / (m->u2 - m->u1));
  if (NL < 4) NL = 4;
  if (NL > NSTEP - 4) NL = NSTEP - 4;
  int NR = NSTEP - NL;
  if (alloc_grid(m, (size_t)NSTEP + 1) != CF_OK) return CF_ENOMEM;
  m->kv = (size_t)NL;
  for (int k = 0; k <= NSTEP; k++) {
    double u = k == NL ? m->uv : k < NL ? m->u1 + (m->uv - m->u1) * k / NL : (k == NSTEP ? m->u2 : m->uv + (m->u2 - m->uv) * (k - NL) / NR);
    double c[3], d1[3], d2[3], x[3];
    directrix(m, f->p1, f->p2, u, c, d1, d2);
    double sp = cf_norm3(d1);
    if (!(sp > 1e-12) || !isfinite(sp)) {
      if (msg) snprintf(msg, len, "the directrix stops at u=%.17g (|c'| = 0) or is not finite; expected a regular curve", u);
      return CF_EINVAL;
    }
    cf_cross3(d1, d2, x);
    m->u[k] = u;
    memcpy(&m->c[3 * k], c, sizeof c);
    m->speed[k] = sp;
    m->kap[k] = cf_dot3(x, f->e) / (sp * sp * sp);
    for (int j = 0; j < n; j++) {
      double dv[3] = {f->V[0] - c[0], f->V[1] - c[1], f->V[2] - c[2]};
      m->w[(size_t)n * k + j] = cf_dot3(f->q[j], dv) / cf_dot3(f->q[j], f->e);
    }
  }
  return CF_OK;
}

/* sigma: the arc length from V, Simpson on each step with the midpoint speed exact */
static void arc_length(cf_miura *m, const pframe *f)
{
  size_t NL = m->kv;
  m->sig[NL] = 0;
  for (int dir = -1; dir <= 1; dir += 2)
    for (int k = (int)NL + dir; k >= 0 && k <= NSTEP; k += dir) {
      double um = 0.5 * (m->u[k] + m->u[k - dir]), c[3], d1[3], d2[3];
      directrix(m, f->p1, f->p2, um, c, d1, d2);
      m->sig[k] = m->sig[k - dir] + (m->u[k] - m->u[k - dir]) / 6 * (m->speed[k - dir] + 4 * cf_norm3(d1) + m->speed[k]);
    }
}

/* the counterclockwise order: the right creases upwards by their slope dw/dsigma at V, then the
 * left ones downwards (their slope seen going left); distinct tangents at V */
static cf_status crease_order(cf_miura *m, const pframe *f, char *msg, size_t len)
{
  int n = m->n;
  double slope[CF_MIURA_MAX];
  for (int j = 0; j < n; j++) slope[j] = -cf_dot3(f->q[j], f->dV) / (cf_dot3(f->q[j], f->e) * cf_norm3(f->dV));
  int cnt = 0;
  for (int pass = 0; pass < 2; pass++) {
    int sd = pass ? -1 : 1, start = cnt;
    for (int j = 0; j < n; j++)
      if (m->side[j] == sd) m->order[cnt++] = j;
    /* insertion sort: right ascending slope; left ascending -slope (descending w) */
    for (int a = start + 1; a < cnt; a++)
      for (int b2 = a; b2 > start; b2--) {
        double ka = sd * slope[m->order[b2]], kb = sd * slope[m->order[b2 - 1]];
        if (pass ? ka > kb : ka < kb) {
          int tmp = m->order[b2];
          m->order[b2] = m->order[b2 - 1];
          m->order[b2 - 1] = tmp;
        }
      }
  }
  for (int a = 0; a + 1 < n; a++)
    if (m->side[m->order[a]] == m->side[m->order[a + 1]] && !(fabs(slope[m->order[a]] - slope[m->order[a + 1]]) > 1e-9)) {
      if (msg) snprintf(msg, len, "creases %d and %d leave the vertex along the same tangent; expected distinct directions",
                        m->order[a] + 1, m->order[a + 1] + 1);
      return CF_EINVAL;
    }
  return CF_OK;
}

/* the order kept at every ruling, inside the sheet: creases meet only at V */
static cf_status creases_apart(const cf_miura *m, char *msg, size_t len)
{
  int n = m->n;
  for (size_t k = 0; k < m->np; k++) {
    if (k == m->kv) continue;
    int right = k > m->kv;
    double prev = -INFINITY;
    for (int a = 0; a < n; a++) {
      int j = m->order[a];
      if ((m->side[j] > 0) != right) continue;
      double w = m->w[(size_t)n * k + (size_t)j];
      if (!(fabs(w) < m->b)) {
        if (msg) snprintf(msg, len, "crease %d leaves the sheet through its edge |w| = b = %.9g at u=%.17g (w = %.9g); expected "
                          "a larger half-width b or a shorter directrix interval", j + 1, m->b, m->u[k], w);
        return CF_EINVAL;
      }
      double key = right ? w : -w;
      if (!(key > prev)) {
        if (msg) snprintf(msg, len, "creases cross at u=%.17g (crease %d); expected creases that meet only at the vertex",
                          m->u[k], j + 1);
        return CF_EINVAL;
      }
      prev = key;
    }
  }
  return CF_OK;
}

/* the sectors' maps M_j (products of the creases' reflections in order) and the closure
 * (Theorem 5.1: the product of all n is I) */
static cf_status sector_maps(cf_miura *m, const pframe *f, char *msg, size_t len)
{
  int n = m->n;
  cf_isometry acc;
  cf_isometry_identity(&acc);
  for (int a = 0; a < n; a++) {
    cf_isometry R;
    reflection(f->q[m->order[a]], f->V, &R);
    cf_isometry_compose(&acc, &R, &acc);
    if (a < n - 1) m->M[a] = acc;
  }
  cf_isometry_identity(&m->M[n - 1]);
  cf_isometry id;
  cf_isometry_identity(&id);
  m->closure = cf_isometry_distance(&acc, &id);
  if (!(m->closure < 1e-9)) {
    double alt = 0;
    for (int a = 0; a < n; a++) alt += (a % 2 ? -1 : 1) * m->angle[m->order[a]];
    double red = alt - CF_PI * round(alt / CF_PI);
    if (msg) snprintf(msg, len, "the sheet does not close around the vertex: the product of the creases' reflections "
                      "differs from I by %.3g (Theorem 5.1: P1 ... Pn = I); counterclockwise the creases' alternating angle sum "
                      "a_o1 - a_o2 + ... is %.9g rad mod pi, expected 0: e.g. crease %d's angle %.17g", m->closure, red,
                      m->order[n - 1] + 1, m->angle[m->order[n - 1]] + red);
    return CF_EINVAL;
  }
  return CF_OK;
}

/* energies: Simpson on each side, per sector and per side, and the error estimate from Simpson on
 * every other point */
static void sector_energies(cf_miura *m)
{
  int n = m->n;
  size_t np = m->np;
  for (int j = 0; j < n; j++) m->energy[j] = m->sector_side[j][0] = m->sector_side[j][1] = 0;
  m->side_energy[0] = m->side_energy[1] = 0;
  m->energy_err = 0;
  for (int sd = 0; sd < 2; sd++) {
    size_t k0 = sd ? m->kv : 0, k1 = sd ? np - 1 : m->kv;
    double h = (m->u[k1] - m->u[k0]) / (double)(k1 - k0), s1 = 0, s2 = 0;
    int half_ok = (k1 - k0) % 4 == 0; /* Simpson on every other point needs an even count of double steps */
    for (size_t k = k0; k <= k1; k++) {
      double lo[CF_MIURA_MAX], hi[CF_MIURA_MAX], wk = (k == k0 || k == k1) ? 1 : ((k - k0) % 2 ? 4 : 2);
      size_t jj = (k - k0) / 2;
      double w2 = (k - k0) % 2 ? 0 : (jj == 0 || jj == (k1 - k0) / 2) ? 1 : (jj % 2 ? 4 : 2);
      cf_miura_intervals(m, k, lo, hi);
      for (int j = 0; j < n; j++) {
        double f = sector_scale(m, j) * m->kap[k] * m->kap[k] * m->speed[k] * (hi[j] - lo[j]), de = wk * h / 3 * f;
        m->energy[j] += de;
        m->side_energy[sd] += de;
        m->sector_side[j][sd] += de;
        s1 += wk * h / 3 * f, s2 += w2 * 2 * h / 3 * f;
      }
    }
    if (half_ok) m->energy_err += fabs(s1 - s2) / 15;
  }
}

/* the folds at V: the sectors' oriented normals det(R) R N, N = c'/|c'| x e; crease o_j between
 * sectors j-1 and j; valley (seen from +N) when (n_(j-1) x n_j).d > 0, d the folded crease leaving
 * V; and the folded crease's binormal (its plane's normal) */
static void crease_folds(cf_miura *m, const pframe *f)
{
  int n = m->n;
  for (int a = 0; a < n; a++) {
    int j = m->order[a], before = (a - 1 + n) % n;
    double na[3], nb[3], d[3], dd[3];
    for (int i = 0; i < 3; i++) {
      na[i] = nb[i] = 0;
      for (int k = 0; k < 3; k++) na[i] += m->M[before].Q[3 * i + k] * f->N[k], nb[i] += m->M[a].Q[3 * i + k] * f->N[k];
    }
    double sa = det3(m->M[before].Q) < 0 ? -1 : 1, sb = det3(m->M[a].Q) < 0 ? -1 : 1;
    for (int i = 0; i < 3; i++) na[i] *= sa, nb[i] *= sb;
    /* the crease's tangent at V on its side: c' + w_j' e, w_j' = -q.c'/(q.e) */
    double wd = -cf_dot3(f->q[j], f->dV) / cf_dot3(f->q[j], f->e);
    for (int i = 0; i < 3; i++) dd[i] = m->side[j] * (f->dV[i] + wd * f->e[i]);
    for (int i = 0; i < 3; i++) {
      d[i] = 0;
      for (int k = 0; k < 3; k++) d[i] += m->M[a].Q[3 * i + k] * dd[k];
    }
    double cr[3];
    cf_cross3(na, nb, cr);
    m->fold[j] = atan2(cf_norm3(cr), cf_dot3(na, nb));
    m->valley[j] = cf_dot3(cr, d) > 0;
    for (int i = 0; i < 3; i++) {
      m->binormal[j][i] = 0;
      for (int k = 0; k < 3; k++) m->binormal[j][i] += m->M[a].Q[3 * i + k] * f->q[j][k];
    }
  }
}

/* the column along the rulings (the helical cell with n creases: the flat cell, a rectangle,
 * repeats by 2b along the rulings): the sheet's edge w = -b lies in the bottom sector (in place),
 * its edge w = b in the top sector (the one counterclockwise after the highest crease on the
 * right), and gen = M_top (. + 2b e) carries the first onto the second; across it the next
 * cell's bottom sector continues the top sector smoothly (the same cylinder, the same map) */
static void column(cf_miura *m, const double e[3])
{
  int n = m->n, nright = 0;
  for (int j = 0; j < n; j++) nright += m->side[j] > 0;
  m->top = (nright - 1 + n) % n;
  cf_isometry tr;
  cf_isometry_identity(&tr);
  for (int i = 0; i < 3; i++) tr.c[i] = 2 * m->b * e[i];
  cf_isometry_compose(&m->M[m->top], &tr, &m->gen);
}

cf_status cf_planar_build(cf_miura *m, char *msg, size_t len)
{
  pframe f;
  cf_status st;
  if ((st = planar_inputs(m, msg, len)) != CF_OK || (st = axis_frame(m, &f, msg, len)) != CF_OK ||
      (st = vertex_frame(m, &f, msg, len)) != CF_OK || (st = crease_dirs(m, &f, msg, len)) != CF_OK ||
      (st = crease_normals(m, &f, msg, len)) != CF_OK)
    return st;
  /* from the grid on, a failure releases it */
  if ((st = sample_grid(m, &f, msg, len)) == CF_OK) {
    arc_length(m, &f);
    if ((st = crease_order(m, &f, msg, len)) == CF_OK && (st = creases_apart(m, msg, len)) == CF_OK)
      st = sector_maps(m, &f, msg, len);
  }
  if (st != CF_OK) {
    cf_miura_clear(m);
    return st;
  }
  sector_energies(m);
  crease_folds(m, &f);
  memcpy(m->vertex, f.V, sizeof f.V);
  memcpy(m->e, f.e, sizeof f.e);
  column(m, f.e);
  return CF_OK;
}

/* the folded point of sector j at grid point k, ruling coordinate w */
static void sector_point(const cf_miura *m, int j, size_t k, double w, double y[3])
{
  double p[3];
  for (int i = 0; i < 3; i++) p[i] = m->c[3 * k + i] + w * m->e[i];
  cf_isometry_apply(&m->M[j], p, y);
}

double cf_miura_energy(const cf_miura *m)
{
  double E = 0;
  for (int j = 0; j < m->n; j++) E += m->energy[j];
  return E * cf_miura_cells(m);
}

double cf_miura_cells(const cf_miura *m)
{
  return m->copies * (m->loops && m->lcell ? (double)m->lcopies[0] * m->lcopies[1] : 1);
}

/* sector_point with cf_isometry_apply's arithmetic in line (the same values bit for bit) */
static inline void sector_point_fast(const cf_miura *m, int j, size_t k, double w, double y[3])
{
  const cf_isometry *g = &m->M[j];
  double p[3];
  for (int i = 0; i < 3; i++) p[i] = m->c[3 * k + i] + w * m->e[i];
  for (int i = 0; i < 3; i++) y[i] = g->Q[3 * i] * p[0] + g->Q[3 * i + 1] * p[1] + g->Q[3 * i + 2] * p[2] + g->c[i];
}

/* what the check and its reference share: the closure, the energy and the column's edges */
static cf_status planar_check_rest(const cf_miura *m, cf_tcheck *r)
{
  int n = m->n;
  r->closure = m->closure;
  r->energy = cf_miura_energy(m);
  /* the column: the edge w = -b as placed by the sector holding it, moved by gen, against the edge
   * w = b as placed by its sector (both must be the bottom and the top sector all along) */
  for (size_t k = 0; k < m->np; k++) {
    double lo[CF_MIURA_MAX], hi[CF_MIURA_MAX];
    cf_miura_intervals(m, k, lo, hi);
    int jb = -1, jt = -1;
    for (int j = 0; j < n; j++) {
      if (hi[j] > lo[j] && lo[j] == -m->b) jb = j;
      if (hi[j] > lo[j] && hi[j] == m->b) jt = j;
    }
    if (jb < 0 || jt < 0) continue; /* at V the crease sectors have no width: top and bottom are there */
    double yb[3], yt[3], g[3];
    sector_point(m, jb, k, -m->b, yb);
    sector_point(m, jt, k, m->b, yt);
    cf_isometry_apply(&m->gen, yb, g);
    for (int i = 0; i < 3; i++) r->stack_position = fmax(r->stack_position, fabs(g[i] - yt[i]));
  }
  return CF_OK;
}

/* fmax(a, v) for a running maximum a that is never NaN (a NaN v leaves a, as fmax does) */
static inline double run_max(double a, double v) { return v > a ? v : a; }

cf_status cf_planar_check(const cf_miura *m, cf_tcheck *r)
{
  memset(r, 0, sizeof *r);
  if (m->np < 3) return CF_EINVAL;
  int n = m->n;
  /* the creases: both sectors place them at the same points */
  double pos = 0;
  for (size_t k = 0; k < m->np; k++)
    for (int a = 0; a < n; a++) {
      int j = m->order[a], before = (a - 1 + n) % n;
      if ((m->side[j] > 0) != (k >= m->kv)) continue;
      double w = m->w[(size_t)n * k + (size_t)j], ya[3], yb[3];
      sector_point_fast(m, before, k, w, ya);
      sector_point_fast(m, a, k, w, yb);
      for (int i = 0; i < 3; i++) pos = run_max(pos, fabs(ya[i] - yb[i]));
    }
  r->position = pos;
  /* isometry: chords along the directrix and across, folded against the flat (sigma, w), with the
   * chords' own O(h^2) curvature error cancelled by Richardson (as for the structures).  The points
   * of the three rows k - 1, k, k + 1 at the columns w = b (c/4 - 1), c = 0..8, are computed once
   * (not once per chord), the chords a row at a time (cf_chord_row: the same values), and since
   * |x|/3 rounds monotonically the maximum of |x| is divided by 3 once */
  enum { RW = CF_CHORD_RW };
  double iso = 0;
  for (int j = 0; j < n; j++)
    for (size_t k = 1; k + 1 < m->np; k += 7) {
      double Y[3][3 * RW], X[3][2 * RW];
      for (int a = 0; a < 3; a++) {
        for (int c = 0; c <= 8; c++) {
          double w = m->b * (c / 4.0 - 1), y[3];
          sector_point_fast(m, j, k + (size_t)a - 1, w, y);
          for (int i = 0; i < 3; i++) Y[a][RW * i + c] = y[i];
          X[a][c] = m->sig[k + (size_t)a - 1], X[a][RW + c] = w;
        }
        for (int c = 9; c < RW; c++) {
          for (int i = 0; i < 3; i++) Y[a][RW * i + c] = Y[a][RW * i + 8];
          for (int i = 0; i < 2; i++) X[a][RW * i + c] = X[a][RW * i + 8];
        }
      }
      double h0[RW], h1[RW], a2[RW], e0[RW], e1[RW], e2[RW];
      cf_chord_row(Y[0], Y[1], X[0], X[1], 0, 8, h0); /* along: (k - 1, c) -> (k, c) */
      cf_chord_row(Y[1], Y[2], X[1], X[2], 0, 8, h1); /* (k, c) -> (k + 1, c) */
      cf_chord_row(Y[0], Y[2], X[0], X[2], 0, 8, a2); /* (k - 1, c) -> (k + 1, c) */
      cf_chord_row(Y[0], Y[1], X[0], X[1], 1, 8, e0); /* diagonal: (k - 1, c) -> (k, c + 1) */
      cf_chord_row(Y[1], Y[2], X[1], X[2], 1, 8, e1); /* (k, c) -> (k + 1, c + 1) */
      cf_chord_row(Y[0], Y[2], X[0], X[2], 2, 8, e2); /* (k - 1, c) -> (k + 1, c + 2) */
      for (int jj = 1; jj < 8; jj++) iso = run_max(iso, fabs(4 * 0.5 * (h0[jj] + h1[jj]) - a2[jj]));
      for (int jj = 1; jj < 8; jj++) iso = run_max(iso, fabs(4 * 0.5 * (e0[jj - 1] + e1[jj]) - e2[jj - 1]));
    }
  r->isometry = iso / 3;
  return planar_check_rest(m, r);
}

/* the check as it was (the reference of tests/test_validate.c: the same values bit for bit) */
cf_status cf_planar_check_reference(const cf_miura *m, cf_tcheck *r)
{
  memset(r, 0, sizeof *r);
  if (m->np < 3) return CF_EINVAL;
  int n = m->n;
  /* the creases: both sectors place them at the same points */
  for (size_t k = 0; k < m->np; k++)
    for (int a = 0; a < n; a++) {
      int j = m->order[a], before = (a - 1 + n) % n;
      if ((m->side[j] > 0) != (k >= m->kv)) continue;
      double w = m->w[(size_t)n * k + (size_t)j], ya[3], yb[3];
      sector_point(m, before, k, w, ya);
      sector_point(m, a, k, w, yb);
      for (int i = 0; i < 3; i++) r->position = fmax(r->position, fabs(ya[i] - yb[i]));
    }
  /* isometry: chords along the directrix and across, folded against the flat (sigma, w), with the
   * chords' own O(h^2) curvature error cancelled by Richardson (as for the structures) */
  for (int j = 0; j < n; j++)
    for (size_t k = 1; k + 1 < m->np; k += 7)
      for (int dj = 0; dj <= 1; dj++)
        for (int jj = 1; jj < 8; jj++) {
          double y[3][3], x[3][2];
          for (int a = 0; a < 3; a++) {
            double w = m->b * ((jj + (a - 1) * dj) / 4.0 - 1);
            sector_point(m, j, k + (size_t)a - 1, w, y[a]);
            x[a][0] = m->sig[k + (size_t)a - 1], x[a][1] = w;
          }
          double d[3];
          const int from[3] = {0, 1, 0}, to[3] = {1, 2, 2};
          for (int q = 0; q < 3; q++) {
            double dy[3] = {y[to[q]][0] - y[from[q]][0], y[to[q]][1] - y[from[q]][1], y[to[q]][2] - y[from[q]][2]};
            double dx[2] = {x[to[q]][0] - x[from[q]][0], x[to[q]][1] - x[from[q]][1]};
            double ly = cf_norm3(dy), lx = sqrt(dx[0] * dx[0] + dx[1] * dx[1]);
            d[q] = (ly - lx) / ly;
          }
          r->isometry = fmax(r->isometry, fabs((4 * 0.5 * (d[0] + d[1]) - d[2]) / 3));
        }
  return planar_check_rest(m, r);
}

cf_status cf_planar_mesh(const cf_miura *m, size_t ns, size_t nv, int copies, cf_mesh *out, int normals)
{
  memset(out, 0, sizeof *out);
  int n = m->n;
  if (ns < 2 || nv < 1 || copies < 1 || m->np < 3 || ns / 2 > m->kv || ns / 2 > m->np - 1 - m->kv) return CF_EINVAL;
  /* blocks: per side, one per interval of the ruling (the sides' creases + 1) */
  size_t half = ns / 2, NR = m->np - 1 - m->kv; /* columns: grid points, evenly spread on each side */
  int nb = 0, cnt[2] = {0, 0};
  for (int j = 0; j < n; j++) cnt[m->side[j] > 0]++;
  nb = cnt[0] + cnt[1] + 2;
  size_t per = (half + 1) * (nv + 1), np1 = per * (size_t)nb, nt1 = 2 * half * nv * (size_t)nb;
  cf_status st = cf_mesh_alloc_blocks(out, np1 * (size_t)copies, nt1 * (size_t)copies, (size_t)nb * (size_t)copies);
  if (st != CF_OK) return st;
  size_t v = 0, t = 0;
  int b = 0;
  /* the cell (copy 0) */
  for (int sd = 0; sd < 2; sd++) {
    size_t k0 = sd ? m->kv : 0, steps = sd ? NR : m->kv;
    /* the sectors on this side, from the bottom, as they stand on the ruling next to V (the
     * intervals keep their sectors along the side) */
    double lo[CF_MIURA_MAX], hi[CF_MIURA_MAX];
    cf_miura_intervals(m, sd ? m->kv + 1 : m->kv - 1, lo, hi);
    int secs[CF_MIURA_MAX + 2], ns2 = 0;
    for (int j = 0; j < n; j++)
      if (hi[j] > lo[j]) secs[ns2++] = j;
    for (int a = 1; a < ns2; a++)
      for (int c2 = a; c2 > 0 && lo[secs[c2]] < lo[secs[c2 - 1]]; c2--) {
        int tmp = secs[c2];
        secs[c2] = secs[c2 - 1];
        secs[c2 - 1] = tmp;
      }
    for (int iv = 0; iv <= cnt[sd]; iv++, b++) {
      int sec = iv < ns2 ? secs[iv] : secs[ns2 - 1];
      out->blk[3 * b] = v, out->blk[3 * b + 1] = half + 1, out->blk[3 * b + 2] = nv + 1;
      size_t base = v;
      for (size_t i = 0; i <= half; i++) {
        size_t k = k0 + (size_t)llround((double)i * (double)steps / (double)half);
        cf_miura_intervals(m, k, lo, hi);
        /* at V itself every crease sector has width 0: the interval collapses to w = 0 */
        double a0 = lo[sec], a1 = hi[sec];
        if (k == m->kv && !(a1 > a0)) a0 = a1 = 0;
        for (size_t jj = 0; jj <= nv; jj++, v++) {
          double w = jj == nv ? a1 : a0 + (a1 - a0) * (double)jj / (double)nv; /* the crease row bit for bit */
          sector_point(m, sec, k, w, &out->y[3 * v]);
          out->x[2 * v] = m->sig[k], out->x[2 * v + 1] = w;
          out->lambda[v] = fabs(m->kap[k]);
          out->density[v] = sector_scale(m, sec) * m->kap[k] * m->kap[k];
          out->h[v] = sector_h(m, sec);
        }
      }
      for (size_t i = 0; i < half; i++)
        for (size_t jj = 0; jj < nv; jj++) {
          int q00 = (int)(base + i * (nv + 1) + jj), q10 = (int)(base + (i + 1) * (nv + 1) + jj);
          int tri1[3] = {q00, q10, q10 + 1}, tri2[3] = {q00, q10 + 1, q00 + 1};
          memcpy(&out->tri[3 * t], tri1, sizeof tri1);
          out->tri_tile[t++] = sec;
          memcpy(&out->tri[3 * t], tri2, sizeof tri2);
          out->tri_tile[t++] = sec;
        }
    }
  }
  /* copy p: the cell moved by gen^p (folded) and by p 2b along the rulings (flat) */
  for (int p = 1; p < copies; p++) {
    cf_isometry gp;
    cf_isometry_power(&m->gen, p, &gp);
    size_t ov = np1 * (size_t)p, ot = nt1 * (size_t)p;
    for (size_t k = 0; k < np1; k++) {
      cf_isometry_apply(&gp, &out->y[3 * k], &out->y[3 * (ov + k)]);
      out->x[2 * (ov + k)] = out->x[2 * k], out->x[2 * (ov + k) + 1] = out->x[2 * k + 1] + 2 * m->b * p;
      out->lambda[ov + k] = out->lambda[k], out->density[ov + k] = out->density[k], out->h[ov + k] = out->h[k];
    }
    for (size_t q = 0; q < nt1; q++) {
      for (int a = 0; a < 3; a++) out->tri[3 * (ot + q) + a] = out->tri[3 * q + a] + (int)ov;
      out->tri_tile[ot + q] = out->tri_tile[q];
    }
    for (int bb = 0; bb < nb; bb++) {
      size_t d = (size_t)(nb * p + bb);
      out->blk[3 * d] = out->blk[3 * bb] + ov, out->blk[3 * d + 1] = out->blk[3 * bb + 1], out->blk[3 * d + 2] = out->blk[3 * bb + 2];
    }
  }
  if (normals) cf_mesh_normals(out);
  return CF_OK;
}

void cf_mesh_block_patches(const cf_mesh *me, int *patch)
{
  for (size_t t = 0; t < me->nt; t++) {
    size_t v = (size_t)me->tri[3 * t], lo = 0, hi = me->nblock; /* the block holding v: blk[3b] <= v */
    while (hi - lo > 1) {
      size_t mid = (lo + hi) / 2;
      if (me->blk[3 * mid] <= v) lo = mid;
      else hi = mid;
    }
    patch[t] = (int)lo;
  }
}

/* ---------------------------------------------------------------- validity */
/* the planar vertex's closure and stacking (its crossing: cf_miura_validate) */
static cf_status planar_validate(const cf_miura *m, cf_tcheck *r, double *thm, char *msg, size_t len, int reference)
{
  if (reference) cf_planar_check_reference(m, r);
  else cf_planar_check(m, r);
  /* Theorem 5.1 on the folded creases' binormals, counterclockwise */
  double b[CF_MIURA_MAX][3], th = 0;
  for (int k = 0; k < m->n; k++) memcpy(b[k], m->binormal[m->order[k]], sizeof b[k]);
  cf_miura_vertex((size_t)m->n, (const double(*)[3])b, &th, NULL, 0);
  if (thm) *thm = th;
  if (!(r->position <= 1e-9) || !(r->isometry <= 1e-7) || !(th <= 1e-9)) {
    snprintf(msg, len, "the vertex does not close: crease mismatch %.3g, isometry %.3g, P1...Pn - I %.3g; expected <= 1e-9, "
            "1e-7, 1e-9", r->position, r->isometry, th);
    return CF_ECLOSE;
  }
  if (m->copies > 1 && !(r->stack_position <= 1e-9)) {
    snprintf(msg, len, "vertex.copies = %d stacks cells along the rulings, but the sheet's edges w = -b and w = b do not "
            "match (%.3g apart): a crease reaches an edge; expected creases inside the sheet", m->copies,
            r->stack_position);
    return CF_ECLOSE;
  }
  return CF_OK;
}

cf_status cf_planar_validate(const cf_miura *m, cf_tcheck *r, double *thm, char *msg, size_t len)
{
  return planar_validate(m, r, thm, msg, len, 0);
}

cf_status cf_planar_validate_reference(const cf_miura *m, cf_tcheck *r, double *thm, char *msg, size_t len)
{
  return planar_validate(m, r, thm, msg, len, 1);
}

void cf_miura_column_screw(const cf_miura *m, cf_miura_screw *s)
{
  memset(s, 0, sizeof *s);
  const double *Q = m->gen.Q;
  s->improper = Q[0] * (Q[4] * Q[8] - Q[5] * Q[7]) - Q[1] * (Q[3] * Q[8] - Q[5] * Q[6]) + Q[2] * (Q[3] * Q[7] - Q[4] * Q[6]) < 0;
  cf_isometry screw = m->gen;
  if (s->improper) cf_isometry_compose(&m->gen, &m->gen, &screw);
  if (m->copies > 1 && cf_screw_params(&screw, s->axis, &s->theta, &s->pitch, s->point) == CF_OK) {
    double d[3] = {m->vertex[0] - s->point[0], m->vertex[1] - s->point[1], m->vertex[2] - s->point[2]};
    double de = d[0] * s->axis[0] + d[1] * s->axis[1] + d[2] * s->axis[2];
    s->radius = sqrt(fmax(0.0, d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - de * de));
  }
}
