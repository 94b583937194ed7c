// SPDX-License-Identifier: MIT
// amphibox — the unit parser: SI prefixes, a few base units, products,
// one quotient and integer powers, converted to SI and checked by dimension.
#include "amph_units.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "amph_spec.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/// Largest power accepted after `^`, so exponents and factors stay finite.
#define MAX_POWER 9

typedef struct base_unit {
    const char *name;
    double factor;
    amph_dim dim;
    int prefixable;
} base_unit;

static const base_unit k_bases[] = {
    {"m", 1.0, {0, 1, 0}, 1},
    {"g", 1e-3, {1, 0, 0}, 1},
    {"s", 1.0, {0, 0, 1}, 1},
    {"rad", 1.0, {0, 0, 0}, 1},
    {"N", 1.0, {1, 1, -2}, 1},
    {"Pa", 1.0, {1, -1, -2}, 1},
    {"W", 1.0, {1, 2, -3}, 1},
    {"J", 1.0, {1, 2, -2}, 1},
    {"Hz", 2.0 * M_PI, {0, 0, -1}, 1},
    {"deg", M_PI / 180.0, {0, 0, 0}, 0},
    {"rpm", 2.0 * M_PI / 60.0, {0, 0, -1}, 0},
};

typedef struct prefix {
    const char *text;
    double factor;
} prefix;

static const prefix k_prefixes[] = {
    {"n", 1e-9}, {"u", 1e-6}, {"\xc2\xb5", 1e-6} /* U+00B5 micro sign */,
    {"\xce\xbc", 1e-6} /* U+03BC greek mu */, {"m", 1e-3}, {"c", 1e-2},
    {"k", 1e3},  {"M", 1e6},  {"G", 1e9},
};

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

static const base_unit *find_base(const char *s, size_t len) {
    for (size_t i = 0; i < COUNT(k_bases); i++)
        if (strlen(k_bases[i].name) == len && memcmp(k_bases[i].name, s, len) == 0) return &k_bases[i];
    return NULL;
}

/// Resolves one factor's name (prefix + base) into factor and dimension.
static int resolve_name(const char *s, size_t len, double *factor, amph_dim *dim) {
    const base_unit *b = find_base(s, len);
    double pf = 1.0;
    if (!b) {
        for (size_t i = 0; i < COUNT(k_prefixes) && !b; i++) {
            size_t pl = strlen(k_prefixes[i].text);
            if (len > pl && memcmp(s, k_prefixes[i].text, pl) == 0) {
                const base_unit *c = find_base(s + pl, len - pl);
                if (c && c->prefixable) {
                    b = c;
                    pf = k_prefixes[i].factor;
                }
            }
        }
    }
    if (!b) return -1;
    *factor = pf * b->factor;
    *dim = b->dim;
    return 0;
}

static int is_name_char(unsigned char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || ch >= 0x80;
}

int amph_unit_parse(const char *text, amph_unit *out, amph_err *err) {
    amph_unit u = {1.0, {0, 0, 0}};
    const char *p = text;
    while (*p == ' ' || *p == '\t') p++;
    if (*p == '\0' || (p[0] == '-' && p[1] == '\0')) {
        *out = u;
        return 0;
    }
    int sign = 1;       /* +1 numerator, -1 denominator */
    int nfactors = 0;   /* factors since the start or the `/` */
    int slashes = 0;
    for (;;) {
        if (*p == '/') {
            if (slashes++) return amph_errf(err, "unit '%s' has more than one '/'", text);
            sign = -1;
            nfactors = 0;
            p++;
            continue;
        }
        const char *name = p;
        while (is_name_char((unsigned char)*p)) p++;
        size_t len = (size_t)(p - name);
        if (len == 0) {
            if (*p == '\0')
                return amph_errf(err, "unit '%s' ends where a unit name is expected", text);
            return amph_errf(err, "unit '%s': unexpected '%c'", text, *p);
        }
        double f;
        amph_dim d;
        if (resolve_name(name, len, &f, &d) != 0) {
            int whole = name == text && name[len] == '\0';
            return amph_errf(err, "unknown unit '%.*s'%s%s%s (known: m g s rad N Pa W J Hz deg rpm; prefixes n u m c k M G)",
                             (int)len, name, whole ? "" : " in '", whole ? "" : text, whole ? "" : "'");
        }
        int power = 1;
        if (*p == '^') {
            p++;
            int neg = 0;
            if (*p == '-' || *p == '+') neg = *p++ == '-';
            if (*p < '0' || *p > '9') return amph_errf(err, "unit '%s': '^' needs an integer power", text);
            power = 0;
            while (*p >= '0' && *p <= '9') {
                power = power * 10 + (*p++ - '0');
                if (power > MAX_POWER)
                    return amph_errf(err, "unit '%s': power larger than %d", text, MAX_POWER);
            }
            if (neg) power = -power;
        }
        int e = sign * power;
        u.factor *= pow(f, e);
        u.dim.kg += e * d.kg;
        u.dim.m += e * d.m;
        u.dim.s += e * d.s;
        nfactors++;
        if (*p == '\0') break;
        if (*p == '*' || *p == '.') {
            p++;
            continue;
        }
        if (*p == '/') continue;
        return amph_errf(err, "unit '%s': unexpected '%c'", text, *p);
    }
    if (nfactors == 0) return amph_errf(err, "unit '%s' ends where a unit name is expected", text);
    *out = u;
    return 0;
}

/// Length of the decimal number at the start of s (sign, digits, point,
/// exponent), or 0 when there is none. Hex, inf and nan are not numbers here.
static size_t scan_number(const char *s) {
    size_t i = 0, digits = 0;
    if (s[i] == '+' || s[i] == '-') i++;
    while (s[i] >= '0' && s[i] <= '9') i++, digits++;
    if (s[i] == '.') {
        i++;
        while (s[i] >= '0' && s[i] <= '9') i++, digits++;
    }
    if (digits == 0) return 0;
    if (s[i] == 'e' || s[i] == 'E') {
        size_t j = i + 1;
        if (s[j] == '+' || s[j] == '-') j++;
        if (s[j] >= '0' && s[j] <= '9') {
            while (s[j] >= '0' && s[j] <= '9') j++;
            i = j;
        }
    }
    return i;
}

int amph_quantity_parse(const char *text, double *si, amph_unit *unit, int *has_unit, amph_err *err) {
    const char *p = text;
    while (*p == ' ' || *p == '\t') p++;
    size_t len = scan_number(p);
    if (len == 0) return amph_errf(err, "'%s' is not a number", text);
    char num[128];
    if (len >= sizeof num) return amph_errf(err, "'%.40s...' is too long for a number", text);
    memcpy(num, p, len);
    num[len] = '\0';
    double v = strtod(num, NULL);
    if (!isfinite(v)) return amph_errf(err, "'%s' is too large", num);
    const char *rest = p + len;
    while (*rest == ' ' || *rest == '\t') rest++;
    amph_unit u = {1.0, {0, 0, 0}};
    if (*rest) {
        if (amph_unit_parse(rest, &u, err) != 0) return -1;
    }
    double r = v * u.factor;
    if (!isfinite(r)) return amph_errf(err, "'%s' is too large", text);
    *si = r;
    if (unit) *unit = u;
    if (has_unit) *has_unit = *rest != '\0';
    return 0;
}

int amph_dim_equal(amph_dim a, amph_dim b) { return a.kg == b.kg && a.m == b.m && a.s == b.s; }

typedef struct dim_name {
    amph_dim dim;
    const char *name;
} dim_name;

static const dim_name k_dim_names[] = {
    {{0, 0, 0}, "dimensionless"},
    {{1, 0, 0}, "mass"},
    {{0, 1, 0}, "length"},
    {{0, 0, 1}, "time"},
    {{0, 0, -1}, "angular speed or frequency"},
    {{0, 0, -2}, "angular acceleration"},
    {{0, 1, -1}, "speed"},
    {{0, 1, -2}, "acceleration"},
    {{1, 1, -2}, "force"},
    {{1, 2, -2}, "torque or energy"},
    {{1, 2, -1}, "torque times time"},
    {{1, -1, -2}, "pressure"},
    {{1, 2, -3}, "power"},
    {{1, -3, 0}, "density"},
    {{1, 2, 0}, "moment of inertia"},
    {{1, 0, -2}, "stiffness"},
    {{1, 0, -1}, "damping"},
    {{0, 2, 0}, "area"},
    {{0, 3, 0}, "volume"},
};

const char *amph_dim_describe(amph_dim d, char *buf, size_t n) {
    if (n == 0) return buf;
    for (size_t i = 0; i < COUNT(k_dim_names); i++) {
        if (amph_dim_equal(d, k_dim_names[i].dim)) {
            snprintf(buf, n, "%s", k_dim_names[i].name);
            return buf;
        }
    }
    const char *names[3] = {"kg", "m", "s"};
    int exps[3] = {d.kg, d.m, d.s};
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < 3; i++) {
        if (exps[i] == 0) continue;
        int w = exps[i] == 1 ? snprintf(buf + used, n - used, "%s%s", used ? "*" : "", names[i])
                             : snprintf(buf + used, n - used, "%s%s^%d", used ? "*" : "", names[i], exps[i]);
        if (w < 0 || (size_t)w >= n - used) break;
        used += (size_t)w;
    }
    return buf;
}

int amph_value_parse(const char *text, const char *name, const char *want, double *si, amph_err *err) {
    amph_unit wu;
    if (amph_unit_parse(want, &wu, err) != 0) return -1;
    amph_unit got;
    int has_unit;
    double v;
    if (amph_quantity_parse(text, &v, &got, &has_unit, err) != 0) {
        if (name && err) {
            char msg[sizeof err->msg];
            snprintf(msg, sizeof msg, "%s", err->msg);
            amph_errf(err, "%s: %s", name, msg);
        }
        return -1;
    }
    if (has_unit && !amph_dim_equal(got.dim, wu.dim)) {
        const char *p = text;
        while (*p == ' ' || *p == '\t') p++;
        p += scan_number(p);
        while (*p == ' ' || *p == '\t') p++;
        char desc[64];
        amph_dim_describe(got.dim, desc, sizeof desc);
        int dimless = want[0] == '\0' || strcmp(want, "-") == 0;
        return amph_errf(err, "%s%swants %s, got %s (%s)", name ? name : "", name ? " " : "",
                         dimless ? "a dimensionless number" : want, p, desc);
    }
    /* The table's units are SI: their factor is 1 (a bare number is SI). */
    *si = has_unit ? v / wu.factor : v;
    return 0;
}

int amph_param_parse(const amph_param *p, const char *text, double *value, amph_err *err) {
    if (p->kind == AMPH_ENUM) {
        int k = amph_param_choice(p, text);
        if (k < 0) return amph_errf(err, "%s: '%s' is not one of %s", p->name, text, p->choices);
        *value = k;
        return 0;
    }
    if (p->kind == AMPH_BOOL) {
        static const char *const yes[] = {"1", "on", "true", "yes"};
        static const char *const no[] = {"0", "off", "false", "no"};
        for (size_t i = 0; i < sizeof yes / sizeof yes[0]; i++) {
            if (strcasecmp(text, yes[i]) == 0) return *value = 1.0, 0;
            if (strcasecmp(text, no[i]) == 0) return *value = 0.0, 0;
        }
        return amph_errf(err, "%s: '%s' is not a boolean (0/1, on/off, true/false)", p->name, text);
    }
    return amph_value_parse(text, p->name, p->unit, value, err);
}
