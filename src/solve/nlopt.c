/* The one NLopt driver: the only file that includes nlopt.h.  Every optimisation of the library
 * (crease paths, quasi-static paths, structure and vertex paths, thickness design) goes through
 * cf_nlopt_minimize with its options in one struct, so that the options cannot drift apart.
 * Success codes are reported, not trusted: NLopt 2.7.1 can report success with violated
 * constraints, so every caller re-checks the result. */
#include "solve/solve.h"

#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>

static nlopt_algorithm algorithm(const char *name, int *ok)
{
  *ok = 1;
  char buf[64];
  snprintf(buf, sizeof buf, "%s", name);
  nlopt_algorithm a = nlopt_algorithm_from_string(buf);
  if ((int)a < 0) *ok = 0;
  return a;
}

static const char *result_name(nlopt_result r)
{
  switch (r) {
  case NLOPT_SUCCESS: return "success";
  case NLOPT_STOPVAL_REACHED: return "stopval reached";
  case NLOPT_FTOL_REACHED: return "ftol reached";
  case NLOPT_XTOL_REACHED: return "xtol reached";
  case NLOPT_MAXEVAL_REACHED: return "maxeval reached";
  case NLOPT_MAXTIME_REACHED: return "maxtime reached";
  case NLOPT_FAILURE: return "failure";
  case NLOPT_INVALID_ARGS: return "invalid arguments";
  case NLOPT_OUT_OF_MEMORY: return "out of memory";
  case NLOPT_ROUNDOFF_LIMITED: return "roundoff limited";
  case NLOPT_FORCED_STOP: return "forced stop";
  default: return "unknown";
  }
}

static int takes_equality(nlopt_algorithm a)
{
  return a == NLOPT_LD_SLSQP || a == NLOPT_LN_COBYLA || a == NLOPT_AUGLAG || a == NLOPT_AUGLAG_EQ ||
         a == NLOPT_LD_AUGLAG || a == NLOPT_LN_AUGLAG || a == NLOPT_LD_AUGLAG_EQ || a == NLOPT_LN_AUGLAG_EQ;
}

static int needs_local(nlopt_algorithm a)
{
  return a == NLOPT_AUGLAG || a == NLOPT_AUGLAG_EQ || a == NLOPT_G_MLSL || a == NLOPT_G_MLSL_LDS;
}

int cf_nlopt_known(const char *name)
{
  int ok;
  (void)algorithm(name, &ok);
  return ok;
}

int cf_nlopt_takes_equality(const char *name)
{
  int ok;
  nlopt_algorithm a = algorithm(name, &ok);
  return ok && takes_equality(a);
}

int cf_nlopt_unboxed(const char *name)
{
  int ok;
  nlopt_algorithm a = algorithm(name, &ok);
  return ok && (a == NLOPT_LD_SLSQP || a == NLOPT_LD_MMA || a == NLOPT_LD_CCSAQ || a == NLOPT_LN_COBYLA ||
                a == NLOPT_AUGLAG || a == NLOPT_AUGLAG_EQ);
}

int cf_nlopt_same(const char *a, const char *b)
{
  int oka, okb;
  nlopt_algorithm x = algorithm(a, &oka), y = algorithm(b, &okb);
  return oka && okb && x == y;
}

/* a local option: 0 takes the main one's value, a negative value leaves NLopt's default */
static double local_tol(double local, double main) { return local == 0 ? main : local; }

cf_status cf_nlopt_minimize(const cf_nlopt_problem *q, double *x, double *fmin, cf_nlopt_report *rep)
{
  int ok, lok;
  nlopt_algorithm alg = algorithm(q->algorithm, &ok);
  nlopt_algorithm lalg = algorithm(q->local_algorithm ? q->local_algorithm : "LD_MMA", &lok);
  rep->result = 0;
  rep->message = "not run";
  rep->evals = 0;
  rep->ran = 0;
  if (!ok || !lok) return CF_EINVAL;
  if (q->m_eq > 0 && !takes_equality(alg)) return CF_EINVAL;
  double *tol = calloc((q->m_ineq > q->m_eq ? q->m_ineq : q->m_eq) + 1, sizeof *tol);
  if (!tol) return CF_ENOMEM;
  if (q->seeded) nlopt_srand(q->seed);
  nlopt_opt opt = nlopt_create(alg, q->n);
  nlopt_opt local = NULL;
  if (!opt || (needs_local(alg) && !(local = nlopt_create(lalg, q->n)))) {
    if (opt) nlopt_destroy(opt);
    free(tol);
    return CF_ENOMEM;
  }
  nlopt_set_lower_bounds(opt, q->lb);
  nlopt_set_upper_bounds(opt, q->ub);
  nlopt_set_min_objective(opt, q->objective, q->data);
  for (unsigned i = 0; i < q->m_ineq || i < q->m_eq; i++) tol[i] = q->ctol;
  if (q->m_eq) nlopt_add_equality_mconstraint(opt, q->m_eq, q->eq, q->data, tol);
  if (q->m_ineq) nlopt_add_inequality_mconstraint(opt, q->m_ineq, q->ineq, q->data, tol);
  nlopt_set_xtol_rel(opt, q->xtol_rel);
  nlopt_set_ftol_rel(opt, q->ftol_rel);
  nlopt_set_maxeval(opt, q->maxeval);
  if (q->maxtime > 0) nlopt_set_maxtime(opt, q->maxtime);
  if (alg == NLOPT_LD_MMA || alg == NLOPT_LD_CCSAQ) nlopt_set_param(opt, "dual_ftol_rel", 1e-8);
  if (local) {
    double lx = local_tol(q->local_xtol_rel, q->xtol_rel), lf = local_tol(q->local_ftol_rel, q->ftol_rel);
    if (lx > 0) nlopt_set_xtol_rel(local, lx);
    if (lf > 0) nlopt_set_ftol_rel(local, lf);
    if (q->local_maxeval > 0) nlopt_set_maxeval(local, q->local_maxeval);
    nlopt_set_local_optimizer(opt, local);
  }
  nlopt_result res = nlopt_optimize(opt, x, fmin);
  rep->ran = 1;
  rep->result = (int)res;
  rep->message = result_name(res);
  rep->evals = nlopt_get_numevals(opt);
  nlopt_destroy(opt);
  if (local) nlopt_destroy(local);
  free(tol);
  return res == NLOPT_OUT_OF_MEMORY ? CF_ENOMEM : res == NLOPT_INVALID_ARGS ? CF_EINVAL : CF_OK;
}
