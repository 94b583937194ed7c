// SPDX-License-Identifier: MIT
// amphibox — the linear vibration analysis of Section 3 of the paper, computed
// from the model, plus the heave and pitch frequencies of the simulated model.
#ifndef AMPH_MODES_H
#define AMPH_MODES_H

#include "amph_export.h"
#include "amph_spec.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Natural frequencies (rad/s) and the inputs derived on the way.
typedef struct amph_modes {
    double ground_twist;   ///< eq 16
    double ground_heave;   ///< eq 17
    double ground_pitch;   ///< eq 18
    double floating_heave; ///< eq 36, always with added mass (eq 22 times L_p)
    double floating_pitch; ///< eq 37, always with added mass
    double sim_heave;      ///< the simulated model's heave, as configured
    double sim_pitch;      ///< the simulated model's pitch, as configured
    double sim_twist;      ///< the simulated model's twist on the ground (robot.rigid 0), each leg pivoting at its foot's lowest point
    /* derived inputs */
    double m_top;  ///< kg, motor + spine + half of each leg
    double m_tot;  ///< kg
    double m_add;  ///< kg, eq 22 times L_p, per foot
    double I_tot;  ///< kg*m^2, about the system's centre of mass (eccentric at the axis)
    double h_G;    ///< m, centre of mass above the waterline at static draft
    double draft;  ///< m, static draft m_tot / (2 rho L_p r2,eq) (amph_robot_static_draft)
} amph_modes;

/// Computes all modes from the model. NaN where a stiffness is negative.
AMPH_API void amph_modes_compute(const amph_spec *m, amph_modes *out);

#ifdef __cplusplus
}
#endif

#endif
