// SPDX-License-Identifier: MIT
// amphibox — linear radiation of a 2-D section at the free surface of deep
// water: added mass and wave damping by a panel method (a source
// distribution over the wetted contour, Frank's close-fit method), with the
// irregular frequencies taken out by sources on the interior waterline
// under an extended condition: no vertical flow there, seen from inside.
//
// Why that condition. At an irregular frequency a source density exists
// whose outer flow is nil: inside the section it leaves a sloshing mode,
// zero on the wetted contour and free on the interior waterline. Sources
// on that waterline with phi_y = 0 under it leave the inside a mixed
// problem (zero on the contour, no flux through the lid) that has no mode
// at any frequency, so the system is regular at all of them. The other
// classic choice, phi = 0 on the interior waterline (Ohmatsu's), meets the
// contour's values in a jump at each waterline corner: its source density
// grows as 1 / r there and the panels do not converge (measured: a33 of
// the half-immersed circle at KR = 0.5 drifts 0.68, 0.70, 0.75, 0.77 over
// 21, 41, 82, 153 lid panels where it should stay at 0.65).
//
// Conventions. x forward, y up, the free surface at y = 0, water below.
// Time goes as e^{-i omega t}; K = omega^2 / g. The wave source at (xi, eta),
// with X = x - xi, Y = y + eta, Z = Y + i |X|, r1 the distance to the
// source and r2 to its image above the surface:
//
//   G = ln r1 + ln r2 + 2 ln K + R(Z) + 2 pi e^{KY} sin(K|X|) - 2 pi i e^{KY} cos(KX),
//   R = -2 Re[ e^{KZ} E1(KZ) + ln(KZ) ]
//
// It is harmonic in the water, holds G_y = K G on y = 0 and radiates waves
// e^{KY} e^{i K |X|} outward (the exponential-integral form of the classic
// principal-value integral; R is continuous, so the logarithms are the only
// singular parts and are integrated exactly over each panel). The potential
// phi = (1 / 2 pi) sum_j sigma_j int_j G ds of constant-strength panels; on
// the body, d phi / dn = sigma / 2 + (1 / 2 pi) sum_j sigma_j int_j dG/dn ds
// = the mode's normal velocity n_k (n out of the body, into the water).
// Force per unit velocity: F_i = -i omega rho int phi_k n_i ds
// = (i omega a_ik - b_ik), so a_ik = -rho Re int phi_k n_i ds and
// b_ik = -rho omega Im int phi_k n_i ds.
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "amph_hydro.h"

#define EULER_GAMMA 0.57721566490153286061

/* e^z E1(z) into *g and e^z E1(z) + ln z into *f (the part that stays
   finite at z = 0), principal branches. Series for |z| <= 15 (at most 6
   digits lost to cancellation there), Lentz's continued fraction beyond. */
static void e1_scaled(double complex z, double complex *g, double complex *f) {
    const double az = cabs(z);
    if (az == 0.0) {
        *g = INFINITY;
        *f = -EULER_GAMMA;
        return;
    }
    if (az <= 15.0) {
        /* E1 = -gamma - ln z - sum_{n>=1} (-z)^n / (n n!) */
        double complex term = 1.0, sum = 0.0;
        for (int n = 1; n < 200; n++) {
            term *= -z / n;
            const double complex add = term / n;
            sum += add;
            if (cabs(add) < 1e-17 * (1.0 + cabs(sum))) break;
        }
        const double complex ez = cexp(z), lz = clog(z);
        *g = ez * (-EULER_GAMMA - lz - sum);
        /* (1 - e^z) ln z is small where ln z is large */
        *f = -ez * (EULER_GAMMA + sum) + (1.0 - ez) * lz;
        return;
    }
    /* e^z E1(z) = 1 / (z + 1 / (1 + 1 / (z + 2 / (1 + 2 / (z + ...))))),
       as the even form: 1 / (z + 1 - 1^2 / (z + 3 - 2^2 / (z + 5 - ...))) */
    const double tiny = 1e-300;
    double complex fr = tiny, C = fr, D = 0.0;
    for (int n = 0; n < 500; n++) {
        const double complex an = n == 0 ? 1.0 : -(double)n * n;
        const double complex bn = z + 2.0 * n + 1.0;
        D = bn + an * D;
        if (cabs(D) < tiny) D = tiny;
        C = bn + an / C;
        if (cabs(C) < tiny) C = tiny;
        D = 1.0 / D;
        const double complex delta = C * D;
        fr *= delta;
        if (cabs(delta - 1.0) < 1e-16) break;
    }
    *g = fr;
    *f = fr + clog(z);
}

/* The regular part of the wave source, W = G - ln r1 - ln r2, and its x
   derivative; its y derivative is K W + 2 K ln r2 (so that G_y = K G on
   y = 0). X = x - xi, Y = y + eta <= 0. */
static void wave_part(double K, double X, double Y, double complex *W, double complex *Wx) {
    const double aX = fabs(X);
    double complex g, f;
    e1_scaled(K * (Y + I * aX), &g, &f);
    const double ey = exp(K * Y), s = sin(K * aX), c = cos(K * aX);
    *W = 2.0 * log(K) - 2.0 * creal(f) + 2.0 * M_PI * ey * s - 2.0 * M_PI * I * ey * c;
    const double sg = X > 0.0 ? 1.0 : X < 0.0 ? -1.0 : 0.0;
    *Wx = sg * (2.0 * K * cimag(g) + 2.0 * M_PI * K * ey * c) + 2.0 * M_PI * I * K * ey * sg * s;
}

void amph_hydro_wave_source(double K, double x, double y, double xi, double eta, double G[2], double Gx[2],
                            double Gy[2]) {
    const double X = x - xi, Y1 = y - eta, Y2 = y + eta;
    const double r1s = X * X + Y1 * Y1, r2s = X * X + Y2 * Y2;
    double complex W, Wx;
    wave_part(K, X, Y2, &W, &Wx);
    const double complex g = 0.5 * log(r1s) + 0.5 * log(r2s) + W;
    const double complex gx = X / r1s + X / r2s + Wx;
    const double complex gy = Y1 / r1s + Y2 / r2s + K * W + K * log(r2s);
    G[0] = creal(g), G[1] = cimag(g);
    Gx[0] = creal(gx), Gx[1] = cimag(gx);
    Gy[0] = creal(gy), Gy[1] = cimag(gy);
}

/* ---------------------------------------------------------------- panels */

/* int over the segment a-b of ln |p - q| ds, and its gradient in p (self:
   p is the segment's middle, where the normal part is the principal value,
   0). */
static void log_panel(const double a[2], const double b[2], double px, double py, int self, double *val,
                      double grad[2]) {
    const double dx = b[0] - a[0], dy = b[1] - a[1], L = sqrt(dx * dx + dy * dy);
    const double tx = dx / L, ty = dy / L, nx = ty, ny = -tx;
    const double u1 = (a[0] - px) * tx + (a[1] - py) * ty, u2 = u1 + L;
    const double h = (px - a[0]) * nx + (py - a[1]) * ny;
    const double s1 = u1 * u1 + h * h, s2 = u2 * u2 + h * h;
    double v = 0.0, ang = 0.0;
    if (s2 > 0.0) v += 0.5 * u2 * log(s2);
    if (s1 > 0.0) v -= 0.5 * u1 * log(s1);
    v -= L;
    if (!self && h != 0.0) {
        ang = atan2(h * (u2 - u1), u1 * u2 + h * h);
        v += h * ang;
    }
    *val = v;
    /* p - q = -u t + h n: int -u / (u^2 + h^2) du = -ln(s2 / s1) / 2 */
    const double lt = (s1 > 0.0 && s2 > 0.0) ? -0.5 * log(s2 / s1) : 0.0;
    grad[0] = lt * tx + ang * nx;
    grad[1] = lt * ty + ang * ny;
}

/* 4-point Gauss-Legendre on [0, 1] */
static const double kGx[4] = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281, 0.9305681557970263};
static const double kGw[4] = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731, 0.1739274225687269};

/* The integrals over panel a-b (sources) at p: of G (into *val) and of its
   gradient in p (grad). K = INFINITY: the high-frequency limit, phi = 0 on
   the surface, G = ln r1 - ln r2. Near the panel (or its image) the
   logarithms are integrated exactly and the regular part at 4 Gauss
   points; far from both (`far`), the logarithms at 2 Gauss points and the
   regular part from its value at the panel's middle (W, Wx: what
   wave_part gives there), which is exact to (K L)^2 / 24 of itself. */
static void panel_green(double K, const double a[2], const double b[2], double px, double py, int self, int far,
                        double complex W_mid, double complex Wx_mid, double complex *val, double complex grad[2]) {
    const double L = hypot(b[0] - a[0], b[1] - a[1]);
    double v1, g1[2], v2, g2[2];
    if (far) {
        v1 = v2 = g1[0] = g1[1] = g2[0] = g2[1] = 0.0;
        static const double t[2] = {0.2113248654051871, 0.7886751345948129};
        for (int k = 0; k < 2; k++) {
            const double qx = a[0] + t[k] * (b[0] - a[0]), qy = a[1] + t[k] * (b[1] - a[1]);
            const double X = px - qx, Y1 = py - qy, Y2 = py + qy;
            const double s1 = X * X + Y1 * Y1, s2 = X * X + Y2 * Y2;
            v1 += 0.25 * log(s1), v2 += 0.25 * log(s2);
            g1[0] += 0.5 * X / s1, g1[1] += 0.5 * Y1 / s1;
            g2[0] += 0.5 * X / s2, g2[1] += 0.5 * Y2 / s2;
        }
        v1 *= L, v2 *= L, g1[0] *= L, g1[1] *= L, g2[0] *= L, g2[1] *= L;
    } else {
        const double ia[2] = {a[0], -a[1]}, ib[2] = {b[0], -b[1]};
        log_panel(a, b, px, py, self, &v1, g1);
        log_panel(ia, ib, px, py, 0, &v2, g2); /* the image panel */
    }
    if (isinf(K)) {
        *val = v1 - v2;
        grad[0] = g1[0] - g2[0];
        grad[1] = g1[1] - g2[1];
        return;
    }
    double complex W = 0.0, Wx = 0.0;
    if (far) {
        W = W_mid * L, Wx = Wx_mid * L;
    } else {
        for (int k = 0; k < 4; k++) {
            const double qx = a[0] + kGx[k] * (b[0] - a[0]), qy = a[1] + kGx[k] * (b[1] - a[1]);
            double complex w, wx;
            wave_part(K, px - qx, py + qy, &w, &wx);
            W += kGw[k] * w;
            Wx += kGw[k] * wx;
        }
        W *= L;
        Wx *= L;
    }
    *val = v1 + v2 + W;
    grad[0] = g1[0] + g2[0] + Wx;
    grad[1] = g1[1] + g2[1] + K * W + 2.0 * K * v2;
}

/* Solves the n x n complex system A x = B (nrhs columns, B n x nrhs, row
   major) in place by Gaussian elimination with partial pivoting. 0, or -1
   when singular. */
static int solve_complex(double complex *A, double complex *B, int n, int nrhs) {
    for (int c = 0; c < n; c++) {
        int p = c;
        double best = cabs(A[c * n + c]);
        for (int r = c + 1; r < n; r++)
            if (cabs(A[r * n + c]) > best) best = cabs(A[r * n + c]), p = r;
        if (!(best > 0.0)) return -1;
        if (p != c) {
            for (int k = 0; k < n; k++) {
                double complex t = A[c * n + k];
                A[c * n + k] = A[p * n + k], A[p * n + k] = t;
            }
            for (int k = 0; k < nrhs; k++) {
                double complex t = B[c * nrhs + k];
                B[c * nrhs + k] = B[p * nrhs + k], B[p * nrhs + k] = t;
            }
        }
        const double complex inv = 1.0 / A[c * n + c];
        for (int r = c + 1; r < n; r++) {
            const double complex m = A[r * n + c] * inv;
            if (m == 0.0) continue;
            for (int k = c + 1; k < n; k++) A[r * n + k] -= m * A[c * n + k];
            for (int k = 0; k < nrhs; k++) B[r * nrhs + k] -= m * B[c * nrhs + k];
        }
    }
    for (int c = n - 1; c >= 0; c--) {
        for (int k = 0; k < nrhs; k++) {
            double complex s = B[c * nrhs + k];
            for (int j = c + 1; j < n; j++) s -= A[c * n + j] * B[j * nrhs + k];
            B[c * nrhs + k] = s / A[c * n + c];
        }
    }
    return 0;
}

/* The wetted contour of pts (counterclockwise, lowered so that the water
   surface is y = 0): the chain of the outline's points under the surface,
   from where it goes under to where it comes up, into w (its ends on
   y = 0). Returns its number of points, 0 when nothing is under water, -1
   when the outline crosses the surface more than twice, and *closed = 1
   when it is all under water (w then the whole outline, not repeated). */
static int wetted_chain(const double (*p)[2], int n, double (*w)[2], int max, int *closed) {
    *closed = 0;
    int down = -1, crossings = 0;
    for (int k = 0; k < n; k++) {
        const double *a = p[k], *b = p[(k + 1) % n];
        const int ain = a[1] < 0.0, bin = b[1] < 0.0;
        if (ain != bin) {
            crossings++;
            if (bin) down = k;
        }
    }
    if (crossings == 0) {
        if (!(p[0][1] < 0.0)) return 0;
        if (n > max) return -1;
        for (int k = 0; k < n; k++) w[k][0] = p[k][0], w[k][1] = p[k][1];
        *closed = 1;
        return n;
    }
    if (crossings != 2) return -1;
    int m = 0;
    for (int s = 0; s <= n && m < max; s++) {
        const int k = (down + s) % n;
        const double *a = p[k], *b = p[(k + 1) % n];
        const int ain = a[1] < 0.0, bin = b[1] < 0.0;
        if (s > 0 && ain) w[m][0] = a[0], w[m][1] = a[1], m++;
        if (ain != bin && m < max) {
            const double t = a[1] / (a[1] - b[1]);
            w[m][0] = a[0] + t * (b[0] - a[0]), w[m][1] = 0.0, m++;
            if (s > 0) break; /* came up */
        }
    }
    return m >= 2 ? m : -1;
}

int amph_hydro_radiation(const double (*pts)[2], int n, double draft, double ref_x, double ref_y, double omega,
                         double g, int panels, int irregular, amph_radiation *out) {
    memset(out, 0, sizeof *out);
    if (n < 3 || n > AMPH_OUTLINE_MAX || !(draft > 0.0) || !(omega >= 0.0) || !(g > 0.0) || panels < 4 ||
        panels > AMPH_RADIATION_MAX_PANELS)
        return -1;
    /* the outline lowered so that its lowest point is `draft` under y = 0 */
    double low = INFINITY;
    for (int k = 0; k < n; k++) low = fmin(low, pts[k][1]);
    double p[AMPH_OUTLINE_MAX][2];
    const double dy = -low - draft;
    for (int k = 0; k < n; k++) p[k][0] = pts[k][0], p[k][1] = pts[k][1] + dy;
    const double rx = ref_x, ry = ref_y + dy;
    double chain[AMPH_OUTLINE_MAX + 2][2];
    int closed;
    const int m = wetted_chain((const double(*)[2])p, n, chain, AMPH_OUTLINE_MAX + 2, &closed);
    if (m <= 0) return -1;
    const int nseg = closed ? m : m - 1;
    /* the chain's panels: each segment cut into pieces no longer than the
       chain's length over `panels` */
    double total = 0.0;
    for (int s = 0; s < nseg; s++) {
        const double *a = chain[s], *b = chain[(s + 1) % m];
        total += hypot(b[0] - a[0], b[1] - a[1]);
    }
    if (!(total > 0.0)) return -1;
    enum { kMax = AMPH_RADIATION_MAX_PANELS + AMPH_OUTLINE_MAX + AMPH_RADIATION_MAX_PANELS / 4 + 8 };
    static _Thread_local double pa[kMax][2], pb[kMax][2];
    int nb = 0;
    for (int s = 0; s < nseg; s++) {
        const double *a = chain[s], *b = chain[(s + 1) % m];
        const double len = hypot(b[0] - a[0], b[1] - a[1]);
        if (!(len > 1e-12 * total)) continue;
        int cuts = (int)ceil(len * panels / total - 1e-9);
        if (cuts < 1) cuts = 1;
        for (int c = 0; c < cuts && nb < kMax; c++) {
            /* a straight side cut in several: closer at its ends, where it
               meets the next side at a corner and the sources grow */
            double t0 = (double)c / cuts, t1 = (double)(c + 1) / cuts;
            if (cuts >= 3) t0 = 0.5 - 0.5 * cos(M_PI * t0), t1 = 0.5 - 0.5 * cos(M_PI * t1);
            pa[nb][0] = a[0] + t0 * (b[0] - a[0]), pa[nb][1] = a[1] + t0 * (b[1] - a[1]);
            pb[nb][0] = a[0] + t1 * (b[0] - a[0]), pb[nb][1] = a[1] + t1 * (b[1] - a[1]);
            nb++;
        }
    }
    /* the interior waterline, from where the chain comes up back to where
       it went under (inside the section) */
    const double beam = closed ? 0.0 : fabs(chain[m - 1][0] - chain[0][0]);
    const double K = omega * omega / g;
    const int hf = !(K < INFINITY);
    int ni = 0;
    if (irregular && !closed && !hf && K > 0.0 && beam > 0.0) {
        /* twice as long as the contour's: the lid only has to hold the
           sloshing modes down (and carry the waves' share of its sources) */
        ni = (int)ceil(beam * panels / (2.0 * total));
        if (ni < 6) ni = 6;
        if (nb + ni > kMax) ni = kMax - nb;
        const double x0 = chain[m - 1][0], x1 = chain[0][0];
        for (int c = 0; c < ni; c++) {
            pa[nb + c][0] = x0 + (x1 - x0) * c / ni, pa[nb + c][1] = 0.0;
            pb[nb + c][0] = x0 + (x1 - x0) * (c + 1) / ni, pb[nb + c][1] = 0.0;
        }
    }
    const int N = nb + ni;
    /* collocation at the panels' middles; modes' normal velocity */
    double mid[kMax][2], nrm[kMax][2], len[kMax], nm[kMax][3];
    for (int j = 0; j < N; j++) {
        mid[j][0] = 0.5 * (pa[j][0] + pb[j][0]), mid[j][1] = 0.5 * (pa[j][1] + pb[j][1]);
        const double ex = pb[j][0] - pa[j][0], ey = pb[j][1] - pa[j][1];
        len[j] = hypot(ex, ey);
        nrm[j][0] = ey / len[j], nrm[j][1] = -ex / len[j];
        nm[j][0] = nrm[j][0];
        nm[j][1] = nrm[j][1];
        nm[j][2] = (mid[j][0] - rx) * nrm[j][1] - (mid[j][1] - ry) * nrm[j][0];
    }
    double complex *A = malloc(sizeof(double complex) * (size_t)N * N);
    double complex *Gb = malloc(sizeof(double complex) * (size_t)nb * N);
    double complex B[kMax * 3];
    if (!A || !Gb) {
        free(A), free(Gb);
        return -1;
    }
    const double Kp = hf ? INFINITY : (K > 0.0 ? K : 1e-300);
    /* the regular part between every two middles, once for each pair (it
       depends on x - xi and y + eta: the same both ways, its x derivative
       the opposite) */
    double complex *Wm = malloc(sizeof(double complex) * 2 * (size_t)N * N);
    if (!Wm) {
        free(A), free(Gb);
        return -1;
    }
    if (!hf)
        for (int i = 0; i < N; i++)
            for (int j = i; j < N; j++) {
                double complex w, wx;
                wave_part(Kp, mid[i][0] - mid[j][0], mid[i][1] + mid[j][1], &w, &wx);
                Wm[2 * (i * N + j)] = Wm[2 * (j * N + i)] = w;
                Wm[2 * (i * N + j) + 1] = wx;
                Wm[2 * (j * N + i) + 1] = -wx;
            }
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            double complex v, gr[2];
            /* far: 3 panel lengths from the panel and from its image */
            const double dx = mid[i][0] - mid[j][0], d1 = mid[i][1] - mid[j][1], d2 = mid[i][1] + mid[j][1];
            const double near2 = 9.0 * len[j] * len[j];
            const int far = i != j && dx * dx + d1 * d1 > near2 && dx * dx + d2 * d2 > near2;
            panel_green(Kp, pa[j], pb[j], mid[i][0], mid[i][1], i == j, far, hf ? 0.0 : Wm[2 * (i * N + j)],
                        hf ? 0.0 : Wm[2 * (i * N + j) + 1], &v, gr);
            if (i < nb) {
                A[i * N + j] = (gr[0] * nrm[i][0] + gr[1] * nrm[i][1]) / (2.0 * M_PI) + (i == j ? 0.5 : 0.0);
                Gb[i * N + j] = v / (2.0 * M_PI);
            } else {
                /* the interior waterline: no vertical flow under it, from
                   inside (the jump of its own sources' layer is -sigma) */
                A[i * N + j] = gr[1] / (2.0 * M_PI) - (i == j ? 1.0 : 0.0);
            }
        }
        for (int k = 0; k < 3; k++) B[i * 3 + k] = i < nb ? nm[i][k] : 0.0;
    }
    free(Wm);
    const int bad = solve_complex(A, B, N, 3);
    if (bad) {
        free(A), free(Gb);
        return -1;
    }
    /* the potentials on the body and the forces */
    double complex F[3][3] = {{0}};
    for (int i = 0; i < nb; i++) {
        double complex phi[3] = {0, 0, 0};
        for (int j = 0; j < N; j++)
            for (int k = 0; k < 3; k++) phi[k] += Gb[i * N + j] * B[j * 3 + k];
        for (int r = 0; r < 3; r++)
            for (int k = 0; k < 3; k++) F[r][k] += phi[k] * nm[i][r] * len[i];
    }
    const double rho = 1.0; /* per unit density: the caller scales */
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 3; k++) {
            out->a[r][k] = -rho * creal(F[r][k]);
            out->b[r][k] = hf ? 0.0 : -rho * omega * cimag(F[r][k]);
        }
    /* the far-field waves: phi ~ A+- e^{Ky} e^{+-iKx} as x -> +-inf */
    if (!hf && K > 0.0)
        for (int k = 0; k < 3; k++) {
            double complex ap = 0.0, am = 0.0;
            for (int j = 0; j < N; j++) {
                double complex ip = 0.0, im = 0.0;
                for (int q = 0; q < 4; q++) {
                    const double qx = pa[j][0] + kGx[q] * (pb[j][0] - pa[j][0]);
                    const double qy = pa[j][1] + kGx[q] * (pb[j][1] - pa[j][1]);
                    ip += kGw[q] * cexp(K * qy - I * K * qx);
                    im += kGw[q] * cexp(K * qy + I * K * qx);
                }
                ap += B[j * 3 + k] * ip * len[j];
                am += B[j * 3 + k] * im * len[j];
            }
            ap *= -I, am *= -I;
            out->wave[k][0][0] = creal(ap), out->wave[k][0][1] = cimag(ap);
            out->wave[k][1][0] = creal(am), out->wave[k][1][1] = cimag(am);
        }
    free(A), free(Gb);
    out->omega = omega;
    out->K = K;
    out->beam = beam;
    out->draft = draft;
    out->panels = nb;
    out->interior = ni;
    out->ref_x = rx;
    out->ref_y = ry;
    return 0;
}

double amph_hydro_wave_drift(const amph_radiation *r, const double u[3][2], double rho, double g, double length) {
    double W2[2];
    for (int side = 0; side < 2; side++) {
        double re = 0.0, im = 0.0;
        for (int m = 0; m < 3; m++) {
            const double ur = u[m][0], ui = u[m][1], ar = r->wave[m][side][0], ai = r->wave[m][side][1];
            re += ur * ar - ui * ai;
            im += ur * ai + ui * ar;
        }
        W2[side] = re * re + im * im;
    }
    /* zeta^2 = (omega / g)^2 |W|^2 */
    return rho * length * r->omega * r->omega / (4.0 * g) * (W2[1] - W2[0]);
}
