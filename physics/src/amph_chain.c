// SPDX-License-Identifier: MIT
// amphibox — a few bodies joined by hinges, stepped without Box2D
// (amph_chain.h).
#include "amph_chain.h"

#include <math.h>

#include "amph_turn.h"


/* Each hinge end's pin in world axes, from its body's centre of mass (end
   2 j: hinge j's on its a, 2 j + 1: on its b). */
static void pins(const amph_chain *ch, double r[][2]) {
    for (int j = 0; j < ch->nh; j++) {
        const amph_chain_hinge *hj = &ch->h[j];
        const amph_chain_body *A = &ch->b[hj->a], *B = &ch->b[hj->b];
        r[2 * j][0] = A->c * hj->pa[0] - A->s * hj->pa[1];
        r[2 * j][1] = A->s * hj->pa[0] + A->c * hj->pa[1];
        r[2 * j + 1][0] = B->c * hj->pb[0] - B->s * hj->pb[1];
        r[2 * j + 1][1] = B->s * hj->pb[0] + B->c * hj->pb[1];
    }
}

/* Each hinge's two ends' separation (b's less a's) into P, negated: the
   velocities' when vel, the positions' otherwise. */
static void separation(const amph_chain *ch, const double r[][2], int vel, double *P) {
    for (int j = 0; j < ch->nh; j++) {
        const amph_chain_body *A = &ch->b[ch->h[j].a], *B = &ch->b[ch->h[j].b];
        const double *ra = r[2 * j], *rb = r[2 * j + 1];
        if (vel) {
            P[2 * j] = -((B->vx - B->w * rb[1]) - (A->vx - A->w * ra[1]));
            P[2 * j + 1] = -((B->vy + B->w * rb[0]) - (A->vy + A->w * ra[0]));
        } else {
            P[2 * j] = -((B->x + rb[0]) - (A->x + ra[0]));
            P[2 * j + 1] = -((B->y + rb[1]) - (A->y + ra[1]));
        }
    }
}

/* What the hinges' impulses P do to each body: the change of its velocity
   (dv, dw) or of its position (as a velocity times 1 s). */
static void respond(const amph_chain *ch, const double r[][2], const double *P, double d[][3]) {
    for (int k = 0; k < ch->nb; k++) {
        const amph_chain_body *B = &ch->b[k];
        double px = 0.0, py = 0.0, ang = 0.0;
        for (int u = 0; u < ch->nend[k]; u++) {
            const int e = ch->end[k][u];
            const double sg = (e & 1) ? 1.0 : -1.0;
            const double qx = sg * P[e & ~1], qy = sg * P[(e & ~1) + 1];
            px += qx, py += qy;
            ang += r[e][0] * qy - r[e][1] * qx;
        }
        d[k][0] = px * B->im, d[k][1] = py * B->im, d[k][2] = ang * B->iI;
    }
}

int amph_chain_prepare(amph_chain *ch) {
    if (ch->nb < 1 || ch->nb > AMPH_CHAIN_MAX_BODIES || ch->nh < 0 || ch->nh > AMPH_CHAIN_MAX_HINGES) return -1;
    for (int k = 0; k < ch->nb; k++) {
        amph_chain_body *B = &ch->b[k];
        if (!(B->m > 0.0) || !(B->I > 0.0) || !isfinite(B->m) || !isfinite(B->I)) return -1;
        B->im = 1.0 / B->m;
        B->iI = 1.0 / B->I;
        ch->nend[k] = 0;
    }
    for (int j = 0; j < ch->nh; j++) {
        const int a = ch->h[j].a, b = ch->h[j].b;
        if (a < 0 || a >= ch->nb || b < 0 || b >= ch->nb || a == b) return -1;
        ch->end[a][ch->nend[a]++] = 2 * j;
        ch->end[b][ch->nend[b]++] = 2 * j + 1;
    }
    return 0;
}

/* The hinges' effective mass matrix K (2 nh square, symmetric): row block
   j, column block k is how hinge j's relative velocity (b's pin less a's)
   moves under a unit impulse at hinge k (+ on its b, - on its a). A body
   turning at w moves its point r by w S(r), S(r) = (-r_y, r_x), and an
   impulse P at r turns it by S(r).P / I: each body adds its share for each
   two hinge ends it carries. r[e] is end e's pin (e = 2 j: a's, 2 j + 1: b's). */
static void effective_mass(const amph_chain *ch, const double r[][2], double K[][kMaxRows]) {
    const int n = 2 * ch->nh;
    for (int i = 0; i < n; i++)
        for (int c = 0; c < n; c++) K[i][c] = 0.0;
    for (int k = 0; k < ch->nb; k++) {
        const amph_chain_body *B = &ch->b[k];
        const int *e = ch->end[k];
        for (int u = 0; u < ch->nend[k]; u++)
            for (int v = 0; v < ch->nend[k]; v++) {
                const double sg = ((e[u] ^ e[v]) & 1) ? -1.0 : 1.0; /* a's end counts minus */
                const double su[2] = {-r[e[u]][1], r[e[u]][0]}, sv[2] = {-r[e[v]][1], r[e[v]][0]};
                double *r0 = &K[e[u] & ~1][e[v] & ~1], *r1 = &K[(e[u] & ~1) + 1][e[v] & ~1];
                r0[0] += sg * (B->im + B->iI * su[0] * sv[0]);
                r0[1] += sg * (B->iI * su[0] * sv[1]);
                r1[0] += sg * (B->iI * su[1] * sv[0]);
                r1[1] += sg * (B->im + B->iI * su[1] * sv[1]);
            }
    }
}

/* K factored in place as L D L^T (K symmetric positive definite when every
   body has mass and inertia): L below the diagonal, 1/D on it. 0, or -1 if
   K is not positive definite. */
static inline int factor(double K[][kMaxRows], int n) {
    double inv_d[kMaxRows];
    for (int c = 0; c < n; c++) {
        double d = K[c][c];
        for (int k = 0; k < c; k++) d -= K[c][k] * K[c][k] * K[k][k];
        if (!(d > 0.0)) return -1;
        /* column c of L, from the rows of K before they are overwritten:
           L[r][k] K[k][k] stands for L[r][k] D[k] until K[k][k] holds 1/D */
        inv_d[c] = 1.0 / d;
        for (int r = c + 1; r < n; r++) {
            double e = K[r][c];
            for (int k = 0; k < c; k++) e -= K[r][k] * K[c][k] * K[k][k];
            K[r][c] = e * inv_d[c];
        }
        K[c][c] = d;
    }
    for (int c = 0; c < n; c++) K[c][c] = inv_d[c];
    return 0;
}

/* Solves K x = rhs, K as factor left it. */
static inline void solve(const double K[][kMaxRows], double *x, int n) {
    for (int r = 0; r < n; r++)
        for (int k = 0; k < r; k++) x[r] -= K[r][k] * x[k];
    for (int r = 0; r < n; r++) x[r] *= K[r][r];
    for (int r = n - 1; r >= 0; r--)
        for (int k = r + 1; k < n; k++) x[r] -= K[k][r] * x[k];
}

/* Turns body B by da (its cos and sin with it): the series to the fourth
   power where that is exact to 1e-15 (the sub-steps' turns and the
   hinges' corrections), amph_small_turn beyond. */
static void turn(amph_chain_body *B, double da) {
    double tc, ts;
    if (fabs(da) < 1e-2) {
        const double d2 = da * da;
        tc = 1.0 - d2 * (0.5 - d2 * (1.0 / 24));
        ts = da * (1.0 - d2 * (1.0 / 6 - d2 * (1.0 / 120)));
    } else {
        amph_small_turn(da, &tc, &ts);
    }
    amph_turn_by(&B->c, &B->s, tc, ts);
    B->a += da;
}

int amph_chain_step(amph_chain *ch, double gx, double gy, double h) {
    const int n = 2 * ch->nh;
    double r[2 * AMPH_CHAIN_MAX_HINGES][2], P[kMaxRows] = {0}, d[AMPH_CHAIN_MAX_BODIES][3];
    /* the velocities from gravity and the forces */
    for (int k = 0; k < ch->nb; k++) {
        amph_chain_body *B = &ch->b[k];
        B->vx += h * (gx + B->fx * B->im);
        B->vy += h * (gy + B->fy * B->im);
        B->w += h * B->t * B->iI;
        B->fx = B->fy = B->t = 0.0;
    }
    /* the hinges' impulses that stop their ends moving apart */
    pins(ch, r);
    separation(ch, r, 1, P);
    effective_mass(ch, r, ch->K);
    ch->factored = 0;
    if (n == 4) { /* two hinges (the legged robot): unrolled */
        if (factor(ch->K, 4) < 0) return -1;
        solve(ch->K, P, 4);
    } else {
        if (factor(ch->K, n) < 0) return -1;
        solve(ch->K, P, n);
    }
    ch->factored = 1;
    respond(ch, r, P, d);
    /* the positions from the velocities */
    for (int k = 0; k < ch->nb; k++) {
        amph_chain_body *B = &ch->b[k];
        B->vx += d[k][0], B->vy += d[k][1], B->w += d[k][2];
        B->x += h * B->vx;
        B->y += h * B->vy;
        turn(B, h * B->w);
    }
    return 0;
}

void amph_chain_correct(amph_chain *ch) {
    if (!ch->factored) return;
    const int n = 2 * ch->nh;
    double r[2 * AMPH_CHAIN_MAX_HINGES][2], P[kMaxRows] = {0}, d[AMPH_CHAIN_MAX_BODIES][3];
    pins(ch, r);
    separation(ch, r, 0, P);
    if (n == 4) solve(ch->K, P, 4);
    else solve(ch->K, P, n);
    respond(ch, r, P, d);
    for (int k = 0; k < ch->nb; k++) {
        amph_chain_body *B = &ch->b[k];
        B->x += d[k][0], B->y += d[k][1];
        turn(B, d[k][2]);
    }
}

double amph_chain_hinge_error(const amph_chain *ch) {
    double r[2 * AMPH_CHAIN_MAX_HINGES][2], e = 0.0;
    pins(ch, r);
    for (int j = 0; j < ch->nh; j++) {
        const amph_chain_body *A = &ch->b[ch->h[j].a], *B = &ch->b[ch->h[j].b];
        e = fmax(e, hypot((B->x + r[2 * j + 1][0]) - (A->x + r[2 * j][0]), (B->y + r[2 * j + 1][1]) - (A->y + r[2 * j][1])));
    }
    return e;
}
