/* curvefold/tile.h: tile boundaries and ruling lengths.  Layer: core (src/core); part of curvefold.h. */
#ifndef CURVEFOLD_TILE_H
#define CURVEFOLD_TILE_H

#include <stddef.h>
#include "frame.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- boundaries */
/* The outer boundary of a tile in the reference plane: a list of pieces.  The ruling length
 * vtilde(s) is the distance from x0(s) along the ruling to the nearest piece it hits. */
typedef enum {
  CF_PIECE_CIRCLE,   /* center, radius */
  CF_PIECE_LINE,     /* point, direction (an infinite straight line) */
  CF_PIECE_CONSTANT, /* vtilde = length, whatever the geometry */
  CF_PIECE_SEGMENT,  /* from point p to q (a polyline is a list of segments) */
  CF_PIECE_CURVE     /* x(u), y(u) for u in [u1, u2], found by root bracketing */
} cf_piece_kind;

typedef struct {
  cf_piece_kind kind;
  double c[2], r;         /* circle */
  double p[2], q[2];      /* line: point p, direction q; segment: p -> q */
  double length;          /* constant */
  cf_field *x, *y;        /* curve (owned), variable u */
  double u1, u2;
  int samples;            /* curve: samples for root bracketing (default 64) */
  int item, sub;          /* position in the problem file: boundary list item, polyline segment */
} cf_piece;

typedef struct {
  size_t n;
  cf_piece *pieces;
} cf_boundary;
void cf_boundary_clear(cf_boundary *b);

/* The distance v > 0 along the unit direction w from x to the nearest piece, and the index
 * of that piece.  CF_EMISS when no piece is hit. */
cf_status cf_boundary_hit(const cf_boundary *b, const double x[2], const double w[2],
                          double *v, size_t *piece);

#ifdef __cplusplus
}
#endif
#endif
