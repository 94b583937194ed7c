// SPDX-License-Identifier: MIT
// amphibox — the spec: every physics parameter of the robot, the water, the
// world and the simulation, in SI units, with the defaults of Table 1 of the
// reference paper. One table (amph_params.c) lists each parameter once; the
// console, `list`, `help`, validation and completion are all generated from it.
// View settings (render, camera, record) are not here: they belong to the
// program that draws (its own table, in the same console namespace).
// amph_compile (amph_model.h) turns a spec into the model a world uses.
//
// Error contract: functions returning int give 0 on success and a negative value
// on error, with a one-line message in *err.
#ifndef AMPH_SPEC_H
#define AMPH_SPEC_H

#include <stddef.h>

#include "amph_error.h"
#include "amph_export.h"
#include "amph_outline.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- enums */

/// How the motor drives the eccentric.
typedef enum amph_motor_mode {
    AMPH_MOTOR_SPEED = 0,  ///< constant angular speed relative to the body
    AMPH_MOTOR_TORQUE = 1, ///< constant torque, from initial speed motor.omega0
} amph_motor_mode;

/// Which water model acts on the feet.
typedef enum amph_water_model {
    AMPH_WATER_PAPER = 0,     ///< Section 4 of the paper, eqs 38-45
    AMPH_WATER_NONE = 1,      ///< no water forces at all
    AMPH_WATER_GEOMETRIC = 2, ///< the real outline clipped at the waterline (amph_hydro.h)
    AMPH_WATER_POTENTIAL = 3, ///< the outline's buoyancy, its potential-flow radiation and a drag without lift
} amph_water_model;

/// Where the paper model's forces act on a foot.
typedef enum amph_force_point {
    AMPH_FORCE_LEG = 0,      ///< one point on the leg line at the foot's bottom (Sections 3.2, 4)
    AMPH_FORCE_CENTROID = 1, ///< the submerged equivalent cuboid's centroid, depth from the lowest point
} amph_force_point;

/// Where the paper model's buoyancy comes from.
typedef enum amph_buoyancy {
    AMPH_BUOYANCY_CUBOID = 0,  ///< eqs 42-43: the equivalent cuboid, linear in the depth (cut by the bottom)
    AMPH_BUOYANCY_OUTLINE = 1, ///< the outline's own part under the surface and above the bottom
} amph_buoyancy;

/// Front and hind foot.
enum { AMPH_FOOT_FRONT = 0, AMPH_FOOT_HIND = 1 };

/// One foot's spec, SI. `foot.X` sets both feet, `foot.front.X` and
/// `foot.hind.X` one of them.
/// Longest foot file name, or inline outline ("x y, x y, ..." in mm), kept
/// for a foot read from one, bytes with the NUL.
#define AMPH_FOOT_FILE_MAX 2048

typedef struct amph_foot_spec {
    int shape;       ///< amph_foot_shape (amph_outline.h)
    double m;        ///< kg
    double r1;       ///< m, half-height of a built-in outline (the D's flat face is 2 r1)
    double r2;       ///< m, bulge or width of a built-in outline
    double length;   ///< m, axial length L_p (out of the plane)
    double attach;   ///< -, height of the leg's end on a built-in outline, 0 bottom .. 1 top
    double cx_fwd, cx_back, cy_fwd, cy_back, cl; ///< -, the paper model's drag and lift coefficients
    double friction;     ///< -, Coulomb friction of the dry foot (Box2D mixes it with the ground's)
    double wet_friction; ///< -, its friction while wet
    double dry_time;     ///< s, how long it stays wet after leaving the water
} amph_foot_spec;

/// How the feet meet the ground.
typedef enum amph_ground_contact {
    AMPH_CONTACT_FOAM = 0,  ///< a compliant foot (the paper's polyurethane foam): pressure per depth, stick springs
    AMPH_CONTACT_BOX2D = 1, ///< Box2D's rigid contact
} amph_ground_contact;

/// How the legs' hinges (robot.rigid 0) are solved while Box2D has no
/// contact to solve (the feet on the foam, afloat, in flight).
typedef enum amph_hinge_solver {
    AMPH_HINGES_EXACT = 0, ///< amphibox's own stepper: every hinge at once, exactly (amph_chain)
    AMPH_HINGES_BOX2D = 1, ///< Box2D's iterations (sim.vel_iters, sim.pos_iters) at every step
} amph_hinge_solver;

/// Where the robot starts.
typedef enum amph_start { AMPH_START_WATER = 0, AMPH_START_GROUND = 1 } amph_start;

/* ---------------------------------------------------------------- model */

/// Every parameter, SI units. Filled with defaults by amph_spec_default().
typedef struct amph_spec {
    /* motor */
    int motor_mode;      ///< amph_motor_mode
    double motor_omega;  ///< rad/s, speed mode; + counterclockwise
    double motor_torque; ///< N*m, torque mode; + counterclockwise
    double motor_omega0; ///< rad/s, initial relative speed in torque mode
    /* robot (U-shaped beam and motor) */
    double m_motor;   ///< kg
    double m_spine;   ///< kg
    double m_leg;     ///< kg, each leg
    double L_v;       ///< m, leg length
    double L_h;       ///< m, spine length (also the body length for BL/s)
    double k_theta;   ///< N*m/rad, leg-spine torsional stiffness
    double c_theta;   ///< N*m*s/rad, leg-spine torsional damping (robot.rigid 0)
    double k_L;       ///< N/m, axial leg stiffness (modes only)
    double I_top;     ///< kg*m^2, motor + spine about the spine centre
    double beam_a;    ///< m, beam section thickness (in the plane)
    double beam_b;    ///< m, beam section width (out of the plane)
    double beam_E;    ///< Pa, Young's modulus of the beam
    int rigid;        ///< 1: one rigid body; 0: legs hinged to the top on springs k_theta
    /* rotor (eccentric mass) */
    double rotor_m;      ///< kg
    double rotor_r;      ///< m, eccentricity r_p
    double rotor_angle0; ///< rad, initial angle from the body's +x axis
    /* feet: front [0] and hind [1] */
    amph_foot_spec foot[2];
    /// The outline of a foot whose shape is AMPH_SHAPE_FILE (m, foot frame),
    /// and the file it came from (set with amph_spec_set_foot_outline).
    amph_outline foot_outline[2];
    char foot_file[2][AMPH_FOOT_FILE_MAX];
    /* water */
    double water_rho;  ///< kg/m^3
    int water_model;   ///< amph_water_model
    int force_point;   ///< amph_force_point (water.model paper)
    int buoyancy;      ///< amph_buoyancy (water.model paper)
    int added_mass;    ///< 1: apply eq 22 added mass (times L_p) to each foot
    double water_cv;   ///< -, added-mass coefficient c_V
    double water_omega;///< rad/s, frequency of the potential model's radiation (0: the motor's)
    int fixed_area;    ///< 1: horizontal drag and lift on the static draft, not the depth of the moment
    /* tether: a soft horizontal spring holding the robot (a thrust meter) */
    int tether_on;       ///< 1: on
    double tether_omega; ///< rad/s, the robot's natural frequency on it
    double tether_zeta;  ///< -, its damping ratio
    /* world */
    double g;           ///< m/s^2
    int ground;         ///< 1: pool floor and banks collide with the robot
    double friction;    ///< -, Coulomb friction robot/ground
    double pool_length; ///< m
    double pool_depth;  ///< m
    double shore_angle; ///< rad, slope of the shores (pi/2: a vertical step)
    double bank;        ///< m, length of flat ground beyond each shore
    int contact;        ///< amph_ground_contact, of the feet with the ground
    double ground_k;    ///< N/m^3, foam contact: pressure per metre of depth
    double ground_damping; ///< s, foam contact: its damping over its stiffness
    double presliding;  ///< m, foam contact: how far a foot's contact moves before its friction is all used
    int start;          ///< amph_start
    double x0;          ///< m, where along the terrain the robot starts
    /* simulation */
    double dt;     ///< s, time step
    int vel_iters; ///< Box2D velocity iterations
    int pos_iters; ///< Box2D position iterations
    int hinges;    ///< amph_hinge_solver
    int ground_substeps; ///< sub-steps a step while a foot is near the ground
    /* metrics */
    double settle; ///< s, skipped at the start of a run by `metrics`
} amph_spec;

/// Fills m with the defaults (Table 1 of the paper and the world defaults).
AMPH_API void amph_spec_default(amph_spec *m);

/// Gives foot `foot` (AMPH_FOOT_FRONT, AMPH_FOOT_HIND, or -1 for both) the
/// outline o, read from `file` (kept to name it), and shape AMPH_SHAPE_FILE.
/// The outline is checked first (amph_outline_check). 0 or negative.
AMPH_API int amph_spec_set_foot_outline(amph_spec *m, int foot, const amph_outline *o, const char *file,
                                         amph_err *err);

struct amph_param;
/// 1 when p is a shape row (foot.shape, foot.front.shape, foot.hind.shape):
/// its values may be outlines as well as built-in shapes.
AMPH_API int amph_param_is_shape_row(const struct amph_param *p);
/// 1 when text is an outline written inline rather than a file's name:
/// "x y, x y, ..." in mm (a number first, a comma, no slash or line break).
AMPH_API int amph_outline_text_is_inline(const char *text);
/// Parses an outline written inline (mm, closed or not: the first vertex is
/// repeated at the end when the last is not it) as a `.foot` file's text;
/// messages name `name` and the vertex ("foot.shape:3: ..."). 0 or negative.
AMPH_API int amph_outline_parse_inline(const char *text, const char *name, amph_outline *o, amph_err *err);

/// The outline of foot i as the spec gives it (built-in or from a file),
/// m, foot frame. 0 or negative.
AMPH_API int amph_spec_foot_outline(const amph_spec *m, int i, amph_outline *out, amph_err *err);

struct amph_param;
/// The file a shape row (`foot.shape`, `foot.front.shape`, ...) holds its
/// outline from, or NULL when its shape is a built-in one (or p is no shape row).
AMPH_API const char *amph_spec_foot_file(const amph_spec *m, const struct amph_param *p);

/// Appends to out[*len..cap) the commands "set NAME VALUE; " that turn spec
/// `from` into spec `now`, values exact (a both-feet row while the feet
/// agree, one-foot rows where they differ, a foot's file by its name).
/// 0, or negative when cap is too small.
AMPH_API int amph_spec_write_sets(const amph_spec *now, const amph_spec *from, char *out, size_t cap,
                                   size_t *len);

/// Checks relations between parameters that single ranges cannot
/// (for example the static draft must fit on the foot). 0 or negative.
AMPH_API int amph_spec_check(const amph_spec *m, amph_err *err);

/* ---------------------------------------------------------------- table */

/// The kind of value a parameter holds.
typedef enum amph_param_kind {
    AMPH_REAL = 0, ///< a double
    AMPH_INT = 1,  ///< an int with a range
    AMPH_BOOL = 2, ///< an int, 0 or 1
    AMPH_ENUM = 3, ///< an int indexing `choices`
} amph_param_kind;

/// One row of the parameter table.
typedef struct amph_param {
    const char *name;    ///< dotted name, e.g. "foot.cx_back"
    const char *unit;    ///< SI unit as text: "m", "kg", "rad/s", "N*m", "-" ...
    amph_param_kind kind;
    size_t offset;       ///< offsetof(the struct the table describes, field)
    double def, min, max;///< default and inclusive range, SI
    int rebuild;         ///< 1: changing it rebuilds the world
    const char *choices; ///< AMPH_ENUM: names separated by '|', e.g. "speed|torque";
                         ///< AMPH_INT: the only values allowed, e.g. "0|1|4|8" (or NULL)
    const char *doc;     ///< one line
    /// 0, or the offset of a second field the row sets to the same value
    /// (`foot.r1` sets foot[0].r1 and foot[1].r1; it reads the first)
    size_t offset2;
    /// 1: no world reads it (the linear modes' stiffness and beam, the
    /// metrics' settle time): changing it changes no run, only what
    /// `modes` or `metrics` report; 0 for every other row
    int no_world;
    /// The range most studies use, SI (the live page's slider spans it; any
    /// value in [min, max] is still accepted); typ_hi not above typ_lo: none
    /// given (the page spans min..max, or around the value)
    double typ_lo, typ_hi;
} amph_param;

/// Row makers for a table describing struct T (field f of T).
#define AMPH_ROW_REAL(T, name, unit, f, def, lo, hi, rb, doc) \
    {name, unit, AMPH_REAL, offsetof(T, f), def, lo, hi, rb, NULL, doc, 0, 0, 0, 0}
/// A real row with its typical range [tlo, thi] (amph_param.typ_lo, typ_hi).
#define AMPH_ROW_REAL_T(T, name, unit, f, def, lo, hi, tlo, thi, rb, doc) \
    {name, unit, AMPH_REAL, offsetof(T, f), def, lo, hi, rb, NULL, doc, 0, 0, tlo, thi}
#define AMPH_ROW_INT(T, name, f, def, lo, hi, rb, doc) {name, "-", AMPH_INT, offsetof(T, f), def, lo, hi, rb, NULL, doc, 0, 0, 0, 0}
#define AMPH_ROW_INT_OF(T, name, f, def, lo, hi, values, rb, doc) \
    {name, "-", AMPH_INT, offsetof(T, f), def, lo, hi, rb, values, doc, 0, 0, 0, 0}
#define AMPH_ROW_BOOL(T, name, f, def, rb, doc) {name, "-", AMPH_BOOL, offsetof(T, f), def, 0, 1, rb, NULL, doc, 0, 0, 0, 0}
#define AMPH_ROW_ENUM(T, name, f, def, choices, nchoices, rb, doc) \
    {name, "-", AMPH_ENUM, offsetof(T, f), def, 0, (nchoices) - 1, rb, choices, doc, 0, 0, 0, 0}

/// Number of rows in the table.
AMPH_API size_t amph_param_count(void);
/// Row i (0 <= i < count).
AMPH_API const amph_param *amph_param_at(size_t i);
/// Row by exact name, or NULL.
AMPH_API const amph_param *amph_param_find(const char *name);
/// 1 when row p sets both feet (`foot.r1`) and the two feet now differ in it.
AMPH_API int amph_param_feet_differ(const amph_spec *m, const amph_param *p);
/// The row of one foot (AMPH_FOOT_FRONT or AMPH_FOOT_HIND) that goes with
/// the both-feet row p (`foot.r1` -> `foot.hind.r1`), or NULL if p is not one.
AMPH_API const amph_param *amph_param_foot_row(const amph_param *p, int foot);
/// The foot a one-foot row sets (`foot.hind.r1` -> AMPH_FOOT_HIND), or -1.
AMPH_API int amph_param_foot_of(const amph_param *p);

/// Reads a parameter's value as a double (ints and enums as their integer).
AMPH_API double amph_param_get(const amph_spec *m, const amph_param *p);
/// Sets a parameter after checking its range (and integrality for int kinds).
/// The message names the parameter, the value, the unit and the range.
AMPH_API int amph_param_set(amph_spec *m, const amph_param *p, double v, amph_err *err);
/// Resolves an enum choice name ("torque") to its index; negative if none.
AMPH_API int amph_param_choice(const amph_param *p, const char *word);
/// Formats the value (enums by name, reals with %.6g) into buf.
AMPH_API void amph_param_format(const amph_spec *m, const amph_param *p, char *buf, size_t n);
/// When a change of row p acts, as a note for `help`, the manual and the
/// docs: "rebuilds the world", "no world reads it: changes no run", or ""
/// (taken over between two steps of a world).
AMPH_API const char *amph_param_takes_effect(const amph_param *p);
/// Formats the range as text ("[0, 1]", "speed|torque") into buf.
AMPH_API void amph_param_format_range(const amph_param *p, char *buf, size_t n);
/// Formats the row's typical range as "[lo, hi]" (SI), or "" when it gives none.
AMPH_API void amph_param_format_typical(const amph_param *p, char *buf, size_t n);

/* ---------------------------------------------------------------- any table */

/* The same rows describe other structs too (the program's view settings):
   these work on the struct at `base` that a row's offset points into. */

/// Reads row p of the struct at base as a double.
AMPH_API double amph_param_value(const void *base, const amph_param *p);
/// Sets row p of the struct at base after checking range and integrality.
AMPH_API int amph_param_store(void *base, const amph_param *p, double v, amph_err *err);
/// Formats row p of the struct at base (enums by name, reals with %.6g).
AMPH_API void amph_param_format_value(const void *base, const amph_param *p, char *buf, size_t n);
/// Formats the value v as row p shows it (enums by name, ints, reals %.6g).
AMPH_API void amph_param_format_number(const amph_param *p, double v, char *buf, size_t n);
/// Formats v so that reading it back gives v exactly: enum names, ints, and
/// reals with the fewest digits (9 to 17) that round-trip.
AMPH_API void amph_param_format_exact(const amph_param *p, double v, char *buf, size_t n);
/// Fills the struct at base with the defaults of rows[0..n).
AMPH_API void amph_param_defaults(void *base, const amph_param *rows, size_t n);
/// Checks that every row of rows[0..n) holds a value in its range.
AMPH_API int amph_param_check_all(const void *base, const amph_param *rows, size_t n, amph_err *err);

#ifdef __cplusplus
}
#endif

#endif
