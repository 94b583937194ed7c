// SPDX-License-Identifier: MIT
// amphibox — values with units, as typed at the console: `10mm`, `0.7g`,
// `24rad/s`, `5e-5N*m`, `200GPa`, `1114g*mm^2`, `90deg`, `2ms`, `300rpm`.
//
// Grammar of a unit: factors joined by `*` or `.`, at most one `/` (every
// factor after it is in the denominator), each factor an optional SI prefix
// (n u µ m c k M G) and a base unit (m g s rad N Pa W J Hz; deg and rpm take
// no prefix), with an optional integer power `^2`, `^-1`. The radian is
// dimensionless; `deg` converts by pi/180; `rpm` and `Hz` count revolutions
// (1 rpm = 2*pi/60 rad/s, 1 Hz = 2*pi rad/s). A bare number is SI.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err.
#ifndef AMPH_UNITS_H
#define AMPH_UNITS_H

#include <stddef.h>

#include "amph_error.h"
#include "amph_export.h"

#ifdef __cplusplus
extern "C" {
#endif

/// A physical dimension: integer exponents of kg, m and s.
typedef struct amph_dim {
    int kg, m, s;
} amph_dim;

/// A parsed unit: a value in this unit times `factor` is the SI value.
typedef struct amph_unit {
    double factor; ///< SI value of one of this unit
    amph_dim dim;  ///< its dimension
} amph_unit;

/// Parses a unit expression ("g*mm^2", "rad/s", "-" or "" for dimensionless).
AMPH_API int amph_unit_parse(const char *text, amph_unit *out, amph_err *err);

/// Parses a number followed by an optional unit ("10mm", "2.5", "3 ms") into
/// its SI value. *unit (may be NULL) receives the unit; has_unit (may be NULL)
/// is set to 0 for a bare number. "abc" fails with "'abc' is not a number".
AMPH_API int amph_quantity_parse(const char *text, double *si, amph_unit *unit, int *has_unit,
                        amph_err *err);

/// Parses a value for the quantity `name` (may be NULL) whose SI unit is
/// `want` (a table unit string such as "m", "N*m/rad", "-"): a bare number is
/// taken as SI; a unit must have want's dimension, else the error reads
/// "foot.r1 wants m, got g (mass)"; other errors read "foot.r1: ...".
AMPH_API int amph_value_parse(const char *text, const char *name, const char *want, double *si,
                     amph_err *err);

/// 1 when the two dimensions are the same.
struct amph_param;
/// Parses text as a value of row p, as `set` takes it: a choice's name
/// (its index), a boolean (1/0, on/off, true/false, yes/no), or a number
/// with an optional unit of the row's dimension (amph_value_parse), into
/// *value (SI). Does not range-check (amph_param_set does). 0, or negative
/// with a message naming the row.
AMPH_API int amph_param_parse(const struct amph_param *p, const char *text, double *value, amph_err *err);

AMPH_API int amph_dim_equal(amph_dim a, amph_dim b);

/// Describes a dimension in words ("mass", "torque or energy") or, when it has
/// no common name, as SI base units ("kg^2*m^-1"), into buf. Returns buf.
AMPH_API const char *amph_dim_describe(amph_dim d, char *buf, size_t n);

#ifdef __cplusplus
}
#endif

#endif
