// SPDX-License-Identifier: MIT
// amphibox — the robot's geometry and lumped mass properties, pure C.
//
// Body frame: origin at the motor axis (the spine centre), x forward (towards
// the front foot), y up. The spine runs along y = 0 over [-L_h/2, L_h/2]; the
// legs hang from its ends to y = -L_v. Each foot is a "D" (half-elliptical
// section, Section 2): its flat face, 2 r1 tall, is vertical on the leg's line
// and faces backward; the curved side bulges r2 forward (DESIGN.md, "Foot
// orientation"). The leg meets the flat face at foot.attach of its height.
#ifndef AMPH_ROBOT_H
#define AMPH_ROBOT_H

#include "amph_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Points on each foot's curved side in the fine outline.
#define AMPH_FOOT_ARC_PTS 33

/// Geometry and masses derived from a model, body frame, SI.
typedef struct amph_robot_geom {
    double leg_x[2];      ///< m, x of the leg (and flat face) of the front [0] and hind [1] foot
    double foot_bottom_y; ///< m, y of the bottom of the flat face
    double foot_mid_y;    ///< m, y of the middle of the flat face (the ellipse centre)
    double r2eq;          ///< m, equivalent cuboid width pi r2 / 4 (Section 4)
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
    /* one foot's outline relative to the leg's x (x) and the body frame (y):
       the flat face bottom, the arc from bottom to top, counterclockwise */
    int n_outline;
    double outline[AMPH_FOOT_ARC_PTS][2];
} amph_robot_geom;

/// Computes the geometry from the model.
void amph_robot_geometry(const amph_model *m, amph_robot_geom *g);

/// Static draft of each foot in the paper's water model, m:
/// m_tot / (2 rho L_p r2,eq) (eqs 19, 42-43 with the dimensionally consistent
/// buoyancy rho g L_p r2,eq y; see DESIGN.md).
double amph_robot_static_draft(const amph_model *m);

#ifdef __cplusplus
}
#endif

#endif
