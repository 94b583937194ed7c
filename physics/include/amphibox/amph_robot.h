// SPDX-License-Identifier: MIT
// amphibox — the robot's geometry and lumped mass properties, pure C.
//
// Body frame: origin at the motor axis (the spine centre), x forward (towards
// the front foot), y up. The spine runs along y = 0 over [-L_h/2, L_h/2]; the
// legs hang from its ends to y = -L_v. Each foot is an outline (amph_outline.h)
// in the frame of its leg's end; the default is the paper's "D"
// (half-elliptical section, Section 2): its flat face, 2 r1 tall, is vertical
// on the leg's line and faces backward, and the curved side bulges r2 forward,
// so that the waterplane width is r2 (Section 3.2) and backward motion meets
// the blunt face and the larger drag c_x,b (Section 4). Each foot's mass
// properties come from its outline (uniform density).
#ifndef AMPH_ROBOT_H
#define AMPH_ROBOT_H

#include "amph_export.h"
#include "amph_spec.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Most points of one foot's outline.
#define AMPH_FOOT_MAX_PTS AMPH_OUTLINE_MAX

/// One foot's shape, body frame, SI.
typedef struct amph_foot_geom {
    int shape;        ///< amph_foot_shape
    double x;         ///< m, x of the leg's line
    double r1, r2;    ///< m, half the outline's height; its width (the D's r1 and r2)
    double r2eq;      ///< m, width of the cuboid with the outline's height and area (pi r2 / 4 for the D, Section 4)
    double area;      ///< m^2, of the outline
    double bottom_y;  ///< m, y of the outline's lowest point at rest
    double top_y;     ///< m, y of its highest point at rest
    double mid_y;     ///< m, halfway between the two
    double xmin, xmax;///< m, its extent along x, relative to `x`
    double cx, cy;    ///< m, its centroid: x relative to `x`, y in the body frame
    double length;    ///< m, axial length L_p (out of the plane)
    double mass;      ///< kg
    double I_c;       ///< kg*m^2, about its centroid (uniform density)
    int convex;       ///< 1: the outline is convex
    /// The outline, counterclockwise: x relative to `x`, y in the body frame.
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
    /* parts for robot.rigid 0: the top (motor + spine) and each leg with its foot */
    double m_top_part, I_top_part;         ///< kg; kg*m^2 about the origin
    double m_leg_part[2], leg_com_dx[2], leg_com_y[2], I_leg_part[2]; ///< leg+foot: kg; com offset from
                                           ///< the leg's x; com y; inertia about its com
    /* the eccentric */
    double m_rotor, r_rotor; ///< kg; m
    double m_tot;            ///< kg, everything
} amph_robot_geom;

/// Computes the geometry from the model. 0, or negative when a foot's
/// outline cannot be made (an error the model check reports first).
AMPH_API int amph_robot_geometry(const amph_spec *m, amph_robot_geom *g, amph_err *err);

/// Total mass of the robot, kg.
AMPH_API double amph_robot_mass(const amph_spec *m);

/// Static draft of the feet in the paper's water model, m, both feet sunk
/// alike: m_tot / (rho (L_p,f r2,eq,f + L_p,h r2,eq,h)), for two equal feet
/// m_tot / (2 rho L_p r2,eq) (eqs 19, 42-43 with the dimensionally
/// consistent buoyancy rho g L_p r2,eq y; see the README, "Where the paper
/// and its formulas differ").
AMPH_API double amph_robot_static_draft(const amph_robot_geom *g, double rho);

#ifdef __cplusplus
}
#endif

#endif
