// SPDX-License-Identifier: MIT
// Section 3 of the paper computed from the model, against the paper's printed
// values where its formulas reproduce them, and against a hand computation
// from the same inputs where they do not.
//
// Hand computation (Table 1; eccentric at its axis, with its mean inertia
// m_p r_p^2 over a turn; the leg a uniform rod; the foot a half ellipse whose
// centroid is 4 r2 / (3 pi) = 2.971 mm forward of the flat face):
//   centre of mass 0.317 mm forward of the motor axis, 18.0 mm below it;
//   waterline at static draft 75 + 10 - 7.579 = 77.421 mm below the axis, so
//   h_G = 77.421 - 18.0 = 59.421 mm;
//   I_tot = 1.24580e-5 kg*m^2 about the centre of mass.
//   m_add (eq 22 times L_p, b_e = r2,eq/2) = 1.49557 g per foot.
//   eq 37: (2*1000*9.81*6.3e-4*0.0425^2 - 0.0075*9.81*0.059421)
//          / (1.24580e-5 + 2*1.49557e-3*(0.0425^2 + 0.059421^2)) -> 25.134 rad/s
//   eq 17: sqrt(2*4.3e6 / 0.005) = 41472.9 rad/s
//   eq 18: sqrt(0.5*0.085^2*4.3e6 / 1.114e-6) = 118085.2 rad/s
// The paper prints 28.8, 38,487.3 and 72,654.4 rad/s for these three; its own
// formulas with Table 1 do not give them (eq 37 needs I_tot and h_G, which it
// does not print; eqs 17-18 differ by 7.2 % and 38 %).
#include "amph_modes.h"
#include "ensure.h"

static amph_modes modes(void) {
    amph_spec m;
    amph_spec_default(&m);
    amph_modes o;
    amph_modes_compute(&m, &o);
    return o;
}

AMPH_TEST(modes, floating_heave_matches_paper) {
    amph_modes o = modes();
    ENSURE_NEAR(o.floating_heave, 34.2, 0.01 * 34.2); /* eq 36, printed 34.2 rad/s */
}

AMPH_TEST(modes, ground_twist_matches_paper) {
    amph_modes o = modes();
    ENSURE_NEAR(o.ground_twist, 108.3, 0.02 * 108.3); /* eq 16, printed 108.3 rad/s */
}

AMPH_TEST(modes, hand_computed) {
    amph_modes o = modes();
    ENSURE_NEAR(o.h_G, 0.059421, 1e-6);
    ENSURE_NEAR(o.I_tot, 1.24580e-5, 1e-9);
    ENSURE_NEAR(o.m_add, 1.49557e-3, 1e-8);
    ENSURE_NEAR(o.floating_pitch, 25.134, 0.01);
    ENSURE_NEAR(o.ground_heave, 41472.9, 0.1);
    ENSURE_NEAR(o.ground_pitch, 118085.2, 0.1);
    ENSURE_NEAR(o.draft, 7.5788e-3, 1e-7);
}

AMPH_TEST(modes, simulated_model) {
    /* Without added mass, heave = sqrt(2 rho g L_p r2,eq / m_tot)
       = sqrt(2*1000*9.81*0.09*5.49779e-3 / 0.0075) = 35.978 rad/s.
       Pitch, forces on the leg lines (water.force_point leg): lever arms
       42.5 -/+ 0.317 mm about the centre of mass (0.317 mm forward),
       buoyancy at the feet's bottoms, a draft below the waterline:
       sqrt((4.8540*(0.042183^2 + 0.042817^2) - 0.0075*9.81*(0.059421 + 0.0075788))
            / 1.24580e-5) = 31.811 rad/s.
       At the cuboid's centroid (centroid): lever arms 42.5 + 2.749 -/+ 0.317,
       buoyancy half a draft below the waterline:
       sqrt((4.8540*(0.044932^2 + 0.040068^2) - 0.0075*9.81*(0.059421 + 0.003789))
            / 1.24580e-5) = 32.231 rad/s. */
    amph_modes o = modes();
    ENSURE_NEAR(o.sim_heave, 35.978, 0.005);
    ENSURE_NEAR(o.sim_pitch, 31.811, 0.01);
    amph_spec m;
    amph_spec_default(&m);
    m.force_point = AMPH_FORCE_CENTROID;
    amph_modes_compute(&m, &o);
    ENSURE_NEAR(o.sim_pitch, 32.231, 0.01);
    amph_spec_default(&m);
    m.added_mass = 1;
    amph_modes_compute(&m, &o);
    /* with the added mass the heave is eq 36 with r2,eq for r2:
       sqrt(9.7080 / (0.0075 + 2*1.49557e-3)) = 30.420 rad/s */
    ENSURE_NEAR(o.sim_heave, 30.420, 0.005);
}
