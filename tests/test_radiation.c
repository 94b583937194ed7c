// SPDX-License-Identifier: MIT
// The panel method's radiation coefficients (water/amph_hydro_radiation.c)
// against an independent solution and against limits and identities.
//
// The independent solution is Ursell's multipole method for the heaving
// half-immersed circle (radius a), written here apart from the panel code:
// the potential is a wave source at the centre plus the multipoles
//   phi_2m = cos(2m t) / r^2m + (K a / (2m - 1)) cos((2m - 1) t) / (a r^(2m-1)),
// t from the downward vertical, each of which meets the free-surface
// condition phi_y = K phi by itself; their strengths are fitted to the
// body's condition d phi / dr = -cos t (unit heave velocity) by least
// squares over Gauss points of the wetted half. The wave source is the
// classic principal-value integral, computed here by quadrature (not the
// exponential integral the panel code uses).
/* before complex.h, whose I would rename their parameters */
#include "amph_sim_internal.h"
#include "compiled.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "amph_hydro.h"
#include "amph_model.h"
#include "ensure.h"

/* ------------------------------------------------ the multipole solution */

/* Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n). */
static void gauss_legendre(int n, double *x, double *w) {
    for (int i = 0; i < n; i++) {
        double z = cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = z;
            for (int k = 2; k <= n; k++) {
                const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
                p0 = p1, p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1.0);
            const double dz = p1 / dp;
            z -= dz;
            if (fabs(dz) < 1e-15) break;
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
}

/* PV int_0^inf e^{k y} (cos kx, sin kx) / (k - K) dk, y < 0, into c, s:
   the pole taken out over [0, 2K], the rest by composite Gauss-Legendre
   out to where e^{k y} < 1e-17. */
static void pv_integrals(double K, double x, double y, double *c, double *s) {
    static double gx[16], gw[16];
    if (gw[0] == 0.0) gauss_legendre(16, gx, gw);
    const double hc = exp(K * y) * cos(K * x), hs = exp(K * y) * sin(K * x);
    double sc = 0.0, ss = 0.0;
    /* [0, 2K]: (h(k) - h(K)) / (k - K), regular; the nodes are symmetric
       about K on each half, so 32 panels are plenty */
    const int np = 64;
    for (int p = 0; p < np; p++) {
        const double k0 = 2.0 * K * p / np, k1 = 2.0 * K * (p + 1) / np;
        for (int q = 0; q < 16; q++) {
            const double k = 0.5 * (k0 + k1) + 0.5 * (k1 - k0) * gx[q], wq = 0.5 * (k1 - k0) * gw[q];
            const double e = exp(k * y);
            sc += wq * (e * cos(k * x) - hc) / (k - K);
            ss += wq * (e * sin(k * x) - hs) / (k - K);
        }
    }
    /* [2K, kmax]: panels a quarter period or 1/(4|y|) long, whichever is shorter */
    const double kmax = 2.0 * K + 40.0 / -y;
    double step = fmin(0.5 * M_PI / fmax(fabs(x), 1e-12), 0.25 / -y);
    for (double k0 = 2.0 * K; k0 < kmax; k0 += step) {
        const double k1 = fmin(k0 + step, kmax);
        for (int q = 0; q < 16; q++) {
            const double k = 0.5 * (k0 + k1) + 0.5 * (k1 - k0) * gx[q], wq = 0.5 * (k1 - k0) * gw[q];
            const double e = exp(k * y) / (k - K);
            sc += wq * e * cos(k * x);
            ss += wq * e * sin(k * x);
        }
    }
    *c = sc, *s = ss;
}

/* The wave source at the origin, Phi0 = -2 PV int e^{ky} cos(kx) / (k - K)
   dk - 2 pi i e^{Ky} cos(Kx) (time as e^{-i omega t}: outgoing waves), and
   its radial derivative at (r, t), t from the downward vertical. */
static void wave_source(double K, double r, double t, double complex *phi, double complex *dr) {
    const double x = r * sin(t), y = -r * cos(t);
    double c, s;
    pv_integrals(K, x, y, &c, &s);
    const double ey = exp(K * y);
    *phi = -2.0 * c - 2.0 * M_PI * I * ey * cos(K * x);
    /* int k e^{ky} cos(kx) / (k - K) = -y / r^2 + K c; with sin: x / r^2 + K s */
    const double r2 = x * x + y * y;
    const double complex px = 2.0 * (x / r2 + K * s) + 2.0 * M_PI * I * K * ey * sin(K * x);
    const double complex py = -2.0 * (-y / r2 + K * c) - 2.0 * M_PI * I * K * ey * cos(K * x);
    *dr = sin(t) * px - cos(t) * py;
}

/* Heave added mass and damping of the half-immersed circle of radius a at
   K a = ka, over rho pi a^2 / 2 and rho omega pi a^2 / 2. */
static void ursell_heave(double ka, double *a33, double *b33) {
    enum { Q = 48, M = 14 };
    const double a = 1.0, K = ka / a;
    double gx[Q], gw[Q];
    gauss_legendre(Q, gx, gw);
    /* unknowns: the source's strength, then M multipoles */
    double complex D[Q][M + 1], P[Q][M + 1];
    double th[Q], wt[Q];
    for (int q = 0; q < Q; q++) {
        th[q] = 0.25 * M_PI * (1.0 + gx[q]);
        wt[q] = 0.25 * M_PI * gw[q];
        wave_source(K, a, th[q], &P[q][0], &D[q][0]);
        for (int m = 1; m <= M; m++) {
            const double n2 = 2.0 * m, n1 = 2.0 * m - 1.0;
            P[q][m] = cos(n2 * th[q]) / pow(a, n2) + K / n1 * cos(n1 * th[q]) / pow(a, n1);
            D[q][m] = -n2 * cos(n2 * th[q]) / pow(a, n2 + 1) - K * cos(n1 * th[q]) / pow(a, n2);
        }
    }
    /* least squares: (D^H W D) c = D^H W (-cos t) */
    double complex N[M + 1][M + 2];
    memset(N, 0, sizeof N);
    for (int i = 0; i <= M; i++) {
        for (int j = 0; j <= M; j++)
            for (int q = 0; q < Q; q++) N[i][j] += wt[q] * conj(D[q][i]) * D[q][j];
        for (int q = 0; q < Q; q++) N[i][M + 1] += wt[q] * conj(D[q][i]) * -cos(th[q]);
    }
    for (int c = 0; c <= M; c++) { /* Gauss-Jordan, pivoting on the largest */
        int p = c;
        for (int r = c + 1; r <= M; r++)
            if (cabs(N[r][c]) > cabs(N[p][c])) p = r;
        for (int k = 0; k <= M + 1; k++) {
            double complex t = N[c][k];
            N[c][k] = N[p][k], N[p][k] = t;
        }
        for (int r = 0; r <= M; r++) {
            if (r == c) continue;
            const double complex f = N[r][c] / N[c][c];
            for (int k = c; k <= M + 1; k++) N[r][k] -= f * N[c][k];
        }
    }
    /* int phi n_y ds over the wetted half-circle, n_y = -cos t, both halves */
    double complex F = 0.0;
    for (int q = 0; q < Q; q++) {
        double complex phi = 0.0;
        for (int m = 0; m <= M; m++) phi += N[m][M + 1] / N[m][m] * P[q][m];
        F += 2.0 * a * wt[q] * phi * -cos(th[q]);
    }
    const double omega = sqrt(K * 9.81), m0 = M_PI * a * a / 2.0;
    *a33 = -creal(F) / m0;
    *b33 = -omega * cimag(F) / (m0 * omega);
}

/* ------------------------------------------------------------ outlines */

/* A circle of radius a, n points, counterclockwise, none on the waterline. */
static int circle(double a, int n, double (*p)[2]) {
    for (int k = 0; k < n; k++) {
        const double t = 2.0 * M_PI * (k + 0.5) / n;
        p[k][0] = a * cos(t), p[k][1] = a * sin(t);
    }
    return n;
}

static void panel_circle(double ka, int panels, int irregular, double *a33, double *b33, amph_radiation *out) {
    double p[AMPH_OUTLINE_MAX][2];
    const int n = circle(1.0, 256, p);
    amph_radiation r;
    const double omega = sqrt(ka * 9.81);
    if (amph_hydro_radiation((const double(*)[2])p, n, 1.0, 0.0, 0.0, omega, 9.81, panels, irregular, &r) != 0) {
        *a33 = *b33 = NAN;
        return;
    }
    const double m0 = M_PI / 2.0;
    *a33 = r.a[1][1] / m0;
    *b33 = r.b[1][1] / (m0 * omega);
    if (out) *out = r;
}

/* The default D, as the model builds it. */
static int default_d(double (*p)[2], double *draft) {
    amph_spec m;
    amph_spec_default(&m);
    amph_model cm;
    if (amph_compile(&m, &cm, NULL) != 0) return 0;
    const amph_foot_geom *fg = &cm.geom.foot[0];
    for (int k = 0; k < fg->n_outline; k++) p[k][0] = fg->outline[k][0], p[k][1] = fg->outline[k][1];
    *draft = cm.draft;
    return fg->n_outline;
}

/* ------------------------------------------------------------------ tests */

AMPH_TEST(radiation, the_wave_source_meets_the_surface_condition_and_radiates) {
    /* G_y = K G on y = 0, and G against the principal-value quadrature */
    const double K = 3.0;
    const double cases[][4] = {{0.3, -0.2, 0.0, -0.25}, {-0.7, -0.05, 0.1, -0.4}, {0.05, -0.6, -0.02, -0.01}};
    for (int c = 0; c < 3; c++) {
        double G[2], Gx[2], Gy[2];
        amph_hydro_wave_source(K, cases[c][0], 0.0, cases[c][2], cases[c][3], G, Gx, Gy);
        ENSURE_NEAR(Gy[0], K * G[0], 1e-9 * (1.0 + fabs(G[0])));
        ENSURE_NEAR(Gy[1], K * G[1], 1e-9 * (1.0 + fabs(G[1])));
        /* against the integral: the source at (xi, eta) seen at (x, y) is
           ln(r1 / r2) - 2 PV int e^{k(y + eta)} cos(kX) / (k - K) - 2 pi i e^{K(y+eta)} cos(KX) */
        const double x = cases[c][0], y = cases[c][1], xi = cases[c][2], eta = cases[c][3];
        amph_hydro_wave_source(K, x, y, xi, eta, G, Gx, Gy);
        double pc, ps;
        pv_integrals(K, x - xi, y + eta, &pc, &ps);
        const double r1 = hypot(x - xi, y - eta), r2 = hypot(x - xi, y + eta);
        ENSURE_NEAR(G[0], log(r1 / r2) - 2.0 * pc, 1e-6);
        ENSURE_NEAR(G[1], -2.0 * M_PI * exp(K * (y + eta)) * cos(K * (x - xi)), 1e-9);
    }
}

AMPH_TEST(radiation, the_half_circle_agrees_with_ursells_multipoles) {
    /* within 2 % in a33 and b33 over K a 0.1 to 2, 64 panels (the outline's
       128 wetted edges each one panel) */
    const double kas[] = {0.1, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0};
    for (size_t k = 0; k < sizeof kas / sizeof kas[0]; k++) {
        double ua, ub, pa, pb;
        ursell_heave(kas[k], &ua, &ub);
        panel_circle(kas[k], 64, 1, &pa, &pb, NULL);
        printf("    K a %.2f: a33 %.4f (multipoles %.4f), b33 %.4f (%.4f)\n", kas[k], pa, ua, pb, ub);
        ENSURE_NEAR(pa, ua, 0.02 * ua);
        ENSURE_NEAR(pb, ub, 0.02 * ub);
    }
}

AMPH_TEST(radiation, the_lid_takes_out_the_irregular_frequency) {
    /* Near the half-circle's first irregular frequency the bare source
       method strays from the multipoles (33 % in b33 at K a 1.80, where
       the section's inside has a sloshing mode); with the lid it does not.
       Scanned over K a 1.5-3.5. */
    double worst_ka = 0.0, worst = 0.0;
    for (double ka = 1.5; ka <= 3.5; ka += 0.05) {
        double ua, ub, pa, pb, la, lb;
        ursell_heave(ka, &ua, &ub);
        panel_circle(ka, 64, 0, &pa, &pb, NULL);
        panel_circle(ka, 64, 1, &la, &lb, NULL);
        ENSURE_NEAR(lb, ub, 0.02 * ub + 0.001); /* the lid: close everywhere */
        ENSURE_NEAR(la, ua, 0.02 * ua);
        const double err = fabs(pb - ub) / ub;
        if (err > worst) worst = err, worst_ka = ka;
    }
    printf("    the bare method's worst b33: %.0f %% off at K a %.2f\n", 100.0 * worst, worst_ka);
    ENSURE(worst > 0.2);
}

AMPH_TEST(radiation, damping_is_the_far_waves_energy_and_vanishes_at_low_frequency) {
    /* b_ij = (omega / 2) Re(A_i+ A_j+* + A_i- A_j-*) per unit density
       (each side's waves carry rho omega |A|^2 / 4), within 1 % */
    double p[AMPH_OUTLINE_MAX][2], draft;
    const int n = default_d(p, &draft);
    ENSURE(n > 0);
    for (double omega = 15.0; omega <= 60.0; omega += 15.0) {
        amph_radiation r;
        ENSURE(amph_hydro_radiation((const double(*)[2])p, n, draft, 0.0, 0.0, omega, 9.81, 64, 1, &r) == 0);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double e = 0.0;
                for (int s = 0; s < 2; s++)
                    e += r.wave[i][s][0] * r.wave[j][s][0] + r.wave[i][s][1] * r.wave[j][s][1];
                e *= 0.5 * omega;
                const double scale = sqrt(fabs(r.b[i][i] * r.b[j][j]));
                ENSURE_NEAR(r.b[i][j], e, 0.01 * scale);
            }
    }
    /* omega -> 0: long waves press on the section as their pressure over
       its beam B (Froude-Krylov: X3 = rho g B zeta), so by Haskind's
       relation each side's wave is A-bar = K B per unit heave and
       b33 = rho g^2 A-bar^2 / omega^3 -> rho omega B^2 (slowly: the 2-D
       source's logarithm); surge radiates as a dipole, b11 -> 0 faster */
    double c[AMPH_OUTLINE_MAX][2];
    const int nc = circle(1.0, 256, c);
    double prev11 = 0.0;
    for (double ka = 1e-3; ka <= 1e-1; ka *= 10.0) {
        amph_radiation r;
        const double omega = sqrt(ka * 9.81);
        ENSURE(amph_hydro_radiation((const double(*)[2])c, nc, 1.0, 0.0, 0.0, omega, 9.81, 64, 1, &r) == 0);
        const double lim = omega * r.beam * r.beam;
        if (ka < 2e-3) ENSURE_NEAR(r.b[1][1], lim, 0.01 * lim);
        ENSURE(r.b[0][0] < 0.1 * r.b[1][1] * (ka / 0.1));
        ENSURE(r.b[0][0] > prev11);
        prev11 = r.b[0][0];
    }
}

AMPH_TEST(radiation, a33_tends_to_its_high_frequency_value) {
    /* the surface a node of the potential: the half of a circle's added
       mass, rho pi a^2 / 2, exactly (the double body moving as one) */
    double c[AMPH_OUTLINE_MAX][2];
    const int n = circle(1.0, 256, c);
    amph_radiation hi;
    ENSURE(amph_hydro_radiation((const double(*)[2])c, n, 1.0, 0.0, 0.0, INFINITY, 9.81, 64, 1, &hi) == 0);
    ENSURE_NEAR(hi.a[1][1] / (M_PI / 2.0), 1.0, 0.01);
    double prev = INFINITY;
    for (double ka = 5.0; ka <= 80.0; ka *= 2.0) {
        amph_radiation r;
        ENSURE(amph_hydro_radiation((const double(*)[2])c, n, 1.0, 0.0, 0.0, sqrt(ka * 9.81), 9.81, 64, 1, &r) == 0);
        const double gap = fabs(r.a[1][1] - hi.a[1][1]) / hi.a[1][1];
        ENSURE(gap < prev);
        prev = gap;
    }
    ENSURE(prev < 0.01);
}

AMPH_TEST(radiation, symmetric_outlines_do_not_couple_and_mirrored_ones_mirror) {
    const double omega = 34.0;
    double rect[4][2] = {{-0.004, -0.01}, {0.004, -0.01}, {0.004, 0.01}, {-0.004, 0.01}};
    amph_radiation r;
    ENSURE(amph_hydro_radiation((const double(*)[2])rect, 4, 0.0076, 0.0, 0.0, omega, 9.81, 64, 1, &r) == 0);
    /* to rounding: the panels are cut alike on both sides */
    ENSURE_SMALL(r.a[0][1], 1e-6 * r.a[1][1]);
    ENSURE_SMALL(r.b[0][1], 1e-6 * r.b[1][1]);
    ENSURE_SMALL(r.a[1][2], 1e-6 * r.a[1][1] * 0.01); /* heave and pitch about the middle */
    double d[AMPH_OUTLINE_MAX][2], m[AMPH_OUTLINE_MAX][2], draft;
    const int n = default_d(d, &draft);
    ENSURE(n > 0);
    for (int k = 0; k < n; k++) m[k][0] = -d[n - 1 - k][0], m[k][1] = d[n - 1 - k][1]; /* mirrored, still counterclockwise */
    amph_radiation rd, rm;
    ENSURE(amph_hydro_radiation((const double(*)[2])d, n, draft, 0.0, 0.0, omega, 9.81, 64, 1, &rd) == 0);
    ENSURE(amph_hydro_radiation((const double(*)[2])m, n, draft, 0.0, 0.0, omega, 9.81, 64, 1, &rm) == 0);
    printf("    the D at %.1f mm, 34 rad/s, per rho: a11 %.3e a33 %.3e a13 %.3e; b11 %.3e b33 %.3e b13 %.3e\n",
           1e3 * draft, rd.a[0][0], rd.a[1][1], rd.a[0][1], rd.b[0][0], rd.b[1][1], rd.b[0][1]);
    ENSURE(fabs(rd.a[0][1]) > 0.02 * sqrt(rd.a[0][0] * rd.a[1][1])); /* the D couples */
    const double sg[3] = {-1.0, 1.0, -1.0}; /* surge and pitch change sign in a mirror */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            const double s = sg[i] * sg[j], tol = 1e-6 * sqrt(fabs(rd.a[i][i] * rd.a[j][j]));
            ENSURE_NEAR(rm.a[i][j], s * rd.a[i][j], tol);
            ENSURE_NEAR(rm.b[i][j], s * rd.b[i][j], 1e-6 * sqrt(fabs(rd.b[i][i] * rd.b[j][j])));
        }
    /* and the coefficients are symmetric (a reciprocity), to the panels' error */
    ENSURE_NEAR(rd.a[0][1], rd.a[1][0], 0.03 * fabs(rd.a[0][1]));
    ENSURE_NEAR(rd.b[0][1], rd.b[1][0], 0.03 * fabs(rd.b[0][1]));
}

/* ------------------------------------------------------ the sim's heave */


/* The robot afloat under the potential model, lifted by `lift` (m) from
   rest and let go: the decay rate and the damped frequency of its heave
   (from the peaks of its centre of mass's height over `seconds`). */
static int free_heave(const amph_spec *m, double lift, double seconds, double *sigma, double *omega_d,
                      amph_model *cm) {
    amph_err e = {{0}};
    amph_sim *s = sim_from(m, cm, &e);
    if (!s) {
        fprintf(stderr, "%s\n", e.msg);
        return -1;
    }
    amph_state st;
    amph_sim_state(s, &st);
    const double y0 = st.com_y;
    /* every robot body lifted alike, at rest */
    for (int k = 0; k < s->nbodies; k++) {
        const int id = k == 0 ? s->top : s->foot_body[k - 1];
        amph_body_state b;
        amph_bw_body(s->w, id, &b);
        amph_bw_set_body(s->w, id, b.x, b.y + lift, b.angle, 0.0, 0.0, 0.0);
    }
    /* the extrema of the height (by a parabola through three samples),
       and each swing's half height from one to the next: free of where
       the rest height is taken */
    double ext_t[128], ext_y[128], prev2 = 0.0, prev1 = 0.0;
    int ne = 0;
    const int n = (int)(seconds / cm->opt.dt);
    for (int k = 0; k < n && ne < 128; k++) {
        if (amph_sim_step(s, &e) != 0) break;
        amph_sim_state(s, &st);
        const double y = st.com_y - y0;
        if (k >= 2 && ((prev1 > prev2 && prev1 >= y) || (prev1 < prev2 && prev1 <= y))) {
            const double den = prev2 - 2.0 * prev1 + y;
            const double u = den != 0.0 ? 0.5 * (prev2 - y) / den : 0.0;
            ext_t[ne] = (k - 1 + u) * cm->opt.dt;
            ext_y[ne] = prev1 - 0.25 * (prev2 - y) * u;
            ne++;
        }
        prev2 = prev1, prev1 = y;
    }
    amph_sim_destroy(s);
    if (ne < 6) return -1;
    /* least squares of ln(swing) on time, and the mean half period */
    double st_ = 0, sy = 0, stt = 0, sty = 0;
    int np = 0;
    for (int k = 0; k + 1 < ne; k++) {
        const double t = 0.5 * (ext_t[k] + ext_t[k + 1]), ly = log(0.5 * fabs(ext_y[k + 1] - ext_y[k]));
        st_ += t, sy += ly, stt += t * t, sty += t * ly;
        np++;
    }
    *sigma = -(np * sty - st_ * sy) / (np * stt - st_ * st_);
    *omega_d = M_PI * (ne - 1) / (ext_t[ne - 1] - ext_t[0]);
    return 0;
}

AMPH_TEST(radiation, the_free_heave_decays_at_the_rate_b33_gives) {
    /* A symmetric foot (no surge coupling), no eccentric, lifted 0.2 mm:
       (M + a33) y'' + b33 y' + k y = 0 decays as exp(-b33 t / (2 (M + a33))),
       the coefficients at the heave frequency the model takes them at
       (water.omega 0 in torque mode). Within 5 %. At this amplitude the
       quadratic drag adds about 1.5 % to the waves' damping; much smaller
       lifts meet Box2D's single-precision positions (a step's move of a
       0.01 mm swing is some 10 float steps of a 7 cm coordinate), which
       measured 3 % more at 0.05 mm and 18 % at 0.01 mm. */
    amph_spec m;
    amph_spec_default(&m);
    m.water_model = AMPH_WATER_POTENTIAL;
    m.motor_mode = AMPH_MOTOR_TORQUE;
    m.motor_torque = 0.0;
    m.rotor_m = 0.0;
    m.foot[0].shape = m.foot[1].shape = AMPH_SHAPE_ELLIPSE;
    double sigma, omega_d;
    amph_model cm;
    ENSURE(free_heave(&m, 2e-4, 1.5, &sigma, &omega_d, &cm) == 0);
    const double B = cm.water.rad_b[0][1][1] + cm.water.rad_b[1][1][1];
    const double A = cm.water.rad_a[0][1][1] + cm.water.rad_a[1][1][1];
    const double want = B / (2.0 * (cm.geom.m_tot + A));
    const double wn = sqrt(omega_d * omega_d + sigma * sigma);
    printf("    ellipse feet: decay %.3f 1/s (b33 gives %.3f), heave %.2f rad/s (coefficients at %.2f), a33 %.2f g "
           "on %.2f g\n", sigma, want, wn, cm.water.omega, 1e3 * A, 1e3 * cm.geom.m_tot);
    ENSURE_NEAR(sigma, want, 0.05 * want);
    /* and it heaves at the frequency the added mass gives (to 2 %) */
    ENSURE_NEAR(wn, cm.water.omega, 0.02 * cm.water.omega);
}

AMPH_TEST(radiation, the_drag_table_holds_the_outlines_cut) {
    /* The potential model's table against amph_hydro_drag_over on the D, at
       depths and tilts between its nodes, in pure translation: buoyancy
       within 0.2 % and 0.1 % of the foot's share of the weight (between
       tilts a shallow cut's area turns fast: 0.26 % of 3 mN at 1.3 mm),
       centroid within 0.02 mm, drag within 1 % (5 % at the
       last depth, where the outline's top goes under) */
    amph_spec m;
    amph_spec_default(&m);
    amph_model cm;
    ENSURE(amph_compile(&m, &cm, NULL) == 0);
    const amph_foot_geom *fg = &cm.geom.foot[0];
    const amph_hydro_coef *hc = &cm.water.foot[0];
    static amph_hydro_table t;
    const double w_half = 0.5 * cm.geom.m_tot * m.g;
    amph_hydro_table_build(hc, (const double(*)[2])fg->outline, fg->n_outline, &t, 0);
    const double tilts[] = {-0.31, -0.07, 0.0, 0.12, 0.44}, depths[] = {0.0013, 0.0051, 0.0076, 0.0123, 0.0191};
    for (int a = 0; a < 5; a++)
        for (int d = 0; d < 5; d++) {
            const double th = tilts[a], ca = cos(th), sa = sin(th);
            double ymin = INFINITY;
            for (int k = 0; k < fg->n_outline; k++) ymin = fmin(ymin, sa * fg->outline[k][0] + ca * fg->outline[k][1]);
            const double oy = -ymin - depths[d];
            const double v[2][2] = {{0.07, -0.04}, {-0.05, 0.09}};
            for (int q = 0; q < 2; q++) {
                amph_hydro_body b = {0.0, oy, ca, sa, 0.0, oy, v[q][0], v[q][1], 0.0};
                amph_hydro_out ex, tb;
                amph_hydro_drag_over(hc, (const double(*)[2])fg->outline, fg->n_outline, &b, 0.0, NULL, &ex);
                ENSURE(amph_hydro_table_forces(&t, hc, (const double(*)[2])fg->outline, fg->n_outline, 0.0, oy, th, &b,
                                               depths[d], &tb) == 0);
                ENSURE_NEAR(tb.fy_buoy, ex.fy_buoy, 0.002 * ex.fy_buoy + 1e-3 * w_half);
                ENSURE_NEAR(tb.px, ex.px, 2e-5);
                ENSURE_NEAR(tb.py, ex.py, 2e-5);
                ENSURE_NEAR(tb.fx_drag, ex.fx_drag, (d == 4 ? 0.05 : 0.01) * fabs(ex.fx_drag) + 1e-9);
                /* (5 % where its top goes under: the law's sums turn there
                   within a node's step; 3 % measured at 19.1 mm, -0.31 rad) */
                const double tol = d == 4 ? 0.05 : 0.01;
                ENSURE_NEAR(tb.fy_drag, ex.fy_drag, tol * fabs(ex.fy_drag) + 1e-9);
            }
        }
    /* beyond its tilts it says so */
    amph_hydro_body b = {0.0, 0.0, cos(0.6), sin(0.6), 0.0, 0.0, 0.0, 0.0, 0.0};
    amph_hydro_out o;
    ENSURE(amph_hydro_table_forces(&t, hc, (const double(*)[2])fg->outline, fg->n_outline, 0.0, 0.0, 0.6, &b, 0.005,
                                   &o) == -1);
}

AMPH_TEST(radiation, the_waves_push_a_foot_away_from_its_larger_wave) {
    /* Momentum: a wave of amplitude zeta carries rho g zeta^2 / 4 a metre
       a second (deep water), so a section sending a larger wave forward
       is pushed backward. The D heaving sends more from its round side,
       forward (4.7 times the amplitude at 40 rad/s); the D turned round is
       pushed the other way, alike; surging alone, a symmetric section
       sends equal waves and is not pushed. Against the formula by hand. */
    double d[AMPH_OUTLINE_MAX][2], m[AMPH_OUTLINE_MAX][2], draft;
    const int n = default_d(d, &draft);
    ENSURE(n > 0);
    for (int k = 0; k < n; k++) m[k][0] = -d[n - 1 - k][0], m[k][1] = d[n - 1 - k][1];
    amph_radiation rd, rm;
    ENSURE(amph_hydro_radiation((const double(*)[2])d, n, draft, 0.0, -0.075, 40.0, 9.81, 64, 1, &rd) == 0);
    ENSURE(amph_hydro_radiation((const double(*)[2])m, n, draft, 0.0, -0.075, 40.0, 9.81, 64, 1, &rm) == 0);
    const double heave[3][2] = {{0.0, 0.0}, {0.05, 0.0}, {0.0, 0.0}}; /* 5 cm/s */
    const double fd = amph_hydro_wave_drift(&rd, heave, 1000.0, 9.81, 0.09);
    const double fm = amph_hydro_wave_drift(&rm, heave, 1000.0, 9.81, 0.09);
    const double ap = hypot(rd.wave[1][0][0], rd.wave[1][0][1]), am = hypot(rd.wave[1][1][0], rd.wave[1][1][1]);
    const double zp = 40.0 / 9.81 * 0.05 * ap, zm = 40.0 / 9.81 * 0.05 * am;
    printf("    the D heaving at 5 cm/s, 40 rad/s: waves %.3f mm forward, %.3f mm back; pushed %.3f mN\n", 1e3 * zp,
           1e3 * zm, 1e3 * fd);
    ENSURE(ap > 3.0 * am);
    ENSURE(fd < 0.0);
    ENSURE_NEAR(fd, 1000.0 * 9.81 * 0.09 / 4.0 * (zm * zm - zp * zp), 1e-9 * fabs(fd));
    ENSURE_NEAR(fm, -fd, 1e-6 * fabs(fd));
    double c[AMPH_OUTLINE_MAX][2];
    const int nc = circle(0.005, 256, c);
    amph_radiation rc;
    ENSURE(amph_hydro_radiation((const double(*)[2])c, nc, 0.005, 0.0, 0.0, 40.0, 9.81, 64, 1, &rc) == 0);
    const double surge[3][2] = {{0.05, 0.0}, {0.0, 0.0}, {0.0, 0.0}};
    ENSURE_SMALL(amph_hydro_wave_drift(&rc, surge, 1000.0, 9.81, 0.09), 1e-6 * fabs(fd));
}
