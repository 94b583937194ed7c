// SPDX-License-Identifier: MIT
// amphibox — the robot's geometry and lumped mass properties, pure C.
//
// Body frame: origin at the motor axis (the spine centre), x forward (towards
// the front foot), y up. The spine runs along y = 0 over [-L_h/2, L_h/2]; the
// legs hang from its ends to y = -L_v. Each foot is a "D" (half-elliptical
// section, Section 2 of the paper): its flat face, 2 r1 tall, is vertical on
// the leg's line and faces backward, and the curved side bulges r2 forward, so
// that the waterplane width is r2 (Section 3.2) and backward motion meets the
// blunt face and the larger drag c_x,b (Section 4). The leg meets the flat
// face at foot.attach of its height.
#ifndef AMPH_ROBOT_H
#define AMPH_ROBOT_H

#include "amph_export.h"
#include "amph_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Points on each foot's curved side in the fine outline.
#define AMPH_FOOT_ARC_PTS 33
/// Most points of one foot's outline.
#define AMPH_FOOT_MAX_PTS 256

/// One foot's shape, body frame, SI.
typedef struct amph_foot_geom {
    double x;         ///< m, x of the leg and of the flat face
    double r1, r2;    ///< m, half-height of the flat face; bulge of the D
    double r2eq;      ///< m, equivalent cuboid width pi r2 / 4 (Section 4)
    double bottom_y;  ///< m, y of the bottom of the flat face
    double mid_y;     ///< m, y of the middle of the flat face (the ellipse centre)
    double length;    ///< m, axial length L_p (out of the plane)
    double mass;      ///< kg
    /// The outline, x relative to `x` and y in the body frame: the flat face
    /// bottom, the arc from bottom to top, counterclockwise.
    int n_outline;
    double outline[AMPH_FOOT_MAX_PTS][2];
} amph_foot_geom;

/// Geometry and masses derived from a model, body frame, SI.
typedef struct amph_robot_geom {
    amph_foot_geom foot[2];     ///< front [0] and hind [1]
    /* rigid part without the eccentric (beam, motor, feet) */
    double m_body;              ///< kg
    double com_x, com_y;        ///< m, its centre of mass
    double I_body;              ///< kg*m^2, about its own centre of mass
    /* parts for robot.rigid 0: the top (motor + spine) and one leg with its foot */
    double m_top_part, I_top_part;         ///< kg; kg*m^2 about the origin
    double m_leg_part, leg_com_dx, leg_com_y, I_leg_part; ///< leg+foot: kg; com offset from the
                                           ///< leg's x; com y; inertia about its com
    /* the eccentric */
    double m_rotor, r_rotor; ///< kg; m
    double m_tot;            ///< kg, everything
} amph_robot_geom;

/// Computes the geometry from the model.
AMPH_API void amph_robot_geometry(const amph_model *m, amph_robot_geom *g);

/// Static draft of each foot in the paper's water model, m:
/// m_tot / (2 rho L_p r2,eq) (eqs 19, 42-43 with the dimensionally consistent
/// buoyancy rho g L_p r2,eq y; see the README, "Where the paper and its
/// formulas differ").
AMPH_API double amph_robot_static_draft(const amph_model *m);

#ifdef __cplusplus
}
#endif

#endif
