// SPDX-License-Identifier: MIT
// The terrain: the default pool's pieces and water worked out by hand, a
// sloping shore's water area against geometry, refused profiles, and the
// robot standing on the Box2D ground built from the pieces.
#include <math.h>
#include <string.h>

#include "amph_terrain.h"
#include "compiled.h"
#include "ensure.h"

/* Signed area of a polygon (counterclockwise positive), m^2. */
static double area(const double (*p)[2], int n) {
    double a = 0.0;
    for (int i = 0; i < n; i++) {
        const double *u = p[i], *v = p[(i + 1) % n];
        a += u[0] * v[1] - v[0] * u[1];
    }
    return 0.5 * a;
}

AMPH_TEST(terrain, default_pool) {
    /* Banks 1 m wide level with the waterline, a floor 0.10 m down from
       x = -2 to 10 m, a 0.05 m slab: three pieces (the two vertical walls
       make none) of 1 x 0.15, 12 x 0.05 and 1 x 0.15 m^2, and one rectangle
       of water 12 x 0.10 m^2. */
    amph_terrain t;
    amph_err e;
    ENSURE(amph_terrain_pool(&t, 2.0, 10.0, 1.0, 0.10, 0.05, M_PI / 2, 0.6, 1, &e) == 0);
    ENSURE(t.npieces == 3);
    ENSURE_NEAR(area((const double(*)[2])t.piece[0].p, t.piece[0].n), 0.15, 1e-12);
    ENSURE_NEAR(area((const double(*)[2])t.piece[1].p, t.piece[1].n), 0.60, 1e-12);
    ENSURE_NEAR(area((const double(*)[2])t.piece[2].p, t.piece[2].n), 0.15, 1e-12);
    ENSURE(t.nwater == 1 && t.water[0].n == 4);
    ENSURE_NEAR(area((const double(*)[2])t.water[0].p, t.water[0].n), 1.2, 1e-12);
    ENSURE_NEAR(t.water[0].p[0][0], -2.0, 0.0);
    ENSURE_NEAR(t.water[0].p[3][0], 10.0, 0.0);
    ENSURE_NEAR(amph_terrain_height(&t, 0.0), -0.10, 1e-15);
    ENSURE_NEAR(amph_terrain_height(&t, -2.5), 0.0, 1e-15);
    ENSURE_NEAR(amph_terrain_height(&t, 50.0), 0.0, 1e-15);
}

AMPH_TEST(terrain, sloping_shore) {
    /* Flat bottom 0.1 m down to x = 0, then a slope up to 0.05 m at
       x = 0.5: it meets the waterline at x = 0.1/0.15 * 0.5 = 1/3 m. The
       water is a 1 x 0.1 rectangle plus a triangle of 1/3 x 0.1 / 2. */
    amph_terrain t;
    memset(&t, 0, sizeof t);
    const double prof[4][2] = {{-1.0, -0.1}, {0.0, -0.1}, {0.5, 0.05}, {1.0, 0.05}};
    t.nprofile = 4;
    memcpy(t.profile, prof, sizeof prof);
    t.base_y = -0.2;
    amph_err e;
    ENSURE(amph_terrain_build(&t, &e) == 0);
    ENSURE(t.nwater == 1);
    const amph_water_region *w = &t.water[0];
    ENSURE_NEAR(w->p[w->n - 1][0], 1.0 / 3.0, 1e-12);
    ENSURE_NEAR(area((const double(*)[2])w->p, w->n), 0.1 + 0.5 * (1.0 / 3.0) * 0.1, 1e-12);
    ENSURE_NEAR(amph_terrain_height(&t, 0.25), -0.025, 1e-12);
    for (int i = 0; i < t.npieces; i++) ENSURE(area((const double(*)[2])t.piece[i].p, t.piece[i].n) > 0.0);
}

AMPH_TEST(terrain, refused_profiles) {
    amph_terrain t;
    memset(&t, 0, sizeof t);
    const double back[3][2] = {{0.0, 0.0}, {1.0, -0.1}, {0.5, 0.0}};
    t.nprofile = 3;
    memcpy(t.profile, back, sizeof back);
    t.base_y = -1.0;
    amph_err e;
    ENSURE(amph_terrain_build(&t, &e) < 0 && strstr(e.msg, "point 3") && strstr(e.msg, "behind"));
    t.profile[2][0] = 2.0;
    t.base_y = -0.05;
    ENSURE(amph_terrain_build(&t, &e) < 0 && strstr(e.msg, "below the base"));
    t.nprofile = 1;
    ENSURE(amph_terrain_build(&t, &e) < 0 && strstr(e.msg, "2 to"));
}

AMPH_TEST(terrain, robot_stands_on_the_floor) {
    /* No water: the robot drops onto the pool floor, built as Box2D polygons
       from the terrain's pieces, and comes to rest with its feet on it:
       the feet's lowest points within 0.3 mm of y = -pool_depth (Box2D's
       polygon skin is 2 x 0.05 mm at 1 unit = 1 cm). */
    amph_spec m;
    amph_spec_default(&m);
    m.water_model = AMPH_WATER_NONE;
    m.pool_depth = 0.04;
    m.motor_omega = 0.0;
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    ENSURE(amph_sim_run(s, 2.0, NULL, &e) == 0);
    amph_state st;
    amph_sim_state(s, &st);
    amph_sim_destroy(s);
    ENSURE_NEAR(st.front.y_low, -0.04, 3e-4);
    ENSURE_NEAR(st.hind.y_low, -0.04, 3e-4);
    ENSURE_SMALL(st.com_vy, 1e-3);
}

AMPH_TEST(terrain, shores_slope_at_their_angle) {
    /* A pool 0.1 m deep from x = -2 to 10 m, shores at 20 degrees: each
       runs 0.1 / tan(20 deg) = 0.27475 m, so the floor spans -1.72525 ..
       9.72525 m, the water's edge is at -2 and 10 m, and half way down the
       far shore the ground is 0.05 m under the waterline. */
    amph_terrain t;
    amph_err e;
    const double a = 20.0 * M_PI / 180.0, run = 0.1 / tan(a);
    ENSURE(amph_terrain_pool(&t, 2.0, 10.0, 1.0, 0.10, 0.05, a, 0.6, 1, &e) == 0);
    ENSURE(t.nwater == 1 && t.nprofile == 6);
    ENSURE_NEAR(t.profile[2][0], -2.0 + run, 1e-12);
    ENSURE_NEAR(t.profile[3][0], 10.0 - run, 1e-12);
    const amph_water_region *w = &t.water[0];
    ENSURE_NEAR(w->p[0][0], -2.0, 1e-12);
    ENSURE_NEAR(w->p[w->n - 1][0], 10.0, 1e-12);
    ENSURE_NEAR(amph_terrain_height(&t, 10.0 - 0.5 * run), -0.05, 1e-12);
    /* the surface's normal on the far shore leans back at the angle */
    double n[2];
    amph_terrain_surface(&t, 10.0 - 0.5 * run, n);
    ENSURE_NEAR(n[0], -sin(a), 1e-12);
    ENSURE_NEAR(n[1], cos(a), 1e-12);
    /* a shore too gentle for the pool is refused */
    ENSURE(amph_terrain_pool(&t, 2.0, 10.0, 1.0, 0.10, 0.05, 0.5 * M_PI / 180.0, 0.6, 1, &e) < 0 &&
           strstr(e.msg, "do not fit"));
}

AMPH_TEST(terrain, the_robot_starts_where_its_medium_is) {
    /* A 3 degree far shore (the water's edge at x = 10 m): at robot.x0
       9.97 m the front foot (42.5 mm ahead) is on the bank and the hind
       foot stands in 72.5 mm x tan 3 deg = 3.80 mm of water, less than the
       7.58 mm draft. robot.start ground stands the robot there, the hind
       foot partly borne by the water: rho g L_p r2,eq 3.80 mm = 18.4 mN
       (eqs 42-43; within 10 %: the foot sinks into the foam and the robot
       leans 2.6 degrees up the slope). Afloat it would touch the ground,
       so robot.start water is refused; at x0 9.6 m (the feet in 18.7 and
       23.2 mm) standing is refused, unless there is no water. */
    amph_spec m;
    amph_spec_default(&m);
    m.shore_angle = 3.0 * M_PI / 180.0;
    m.motor_omega = 0.0;
    m.x0 = 9.97;
    m.start = AMPH_START_GROUND;
    amph_err e;
    amph_state st;
    ENSURE(state_after(&m, 2.0, &st, &e) == 0);
    const double buoy = st.front.fy_buoy + st.hind.fy_buoy;
    fprintf(stderr, "  standing in the shallows: the water bears %.1f of %.1f mN\n", 1e3 * buoy, 1e3 * 7.5e-3 * 9.81);
    const double depth = (10.0 - (9.97 - 0.0425)) * tan(3.0 * M_PI / 180.0);
    ENSURE_NEAR(buoy, 1000.0 * 9.81 * 0.09 * (M_PI * 0.007 / 4.0) * depth, 0.1 * 18.4e-3);
    ENSURE(st.front.contact != AMPH_CONTACT_FLIGHT && st.hind.contact != AMPH_CONTACT_FLIGHT);
    ENSURE_SMALL(st.com_vy, 1e-3);
    amph_model cm;
    m.start = AMPH_START_WATER;
    ENSURE(amph_compile(&m, &cm, &e) < 0 && strstr(e.msg, "not float"));
    m.start = AMPH_START_GROUND;
    m.x0 = 9.6;
    ENSURE(amph_compile(&m, &cm, &e) < 0 && strstr(e.msg, "deeper than its draft"));
    m.water_model = AMPH_WATER_NONE;
    ENSURE(amph_compile(&m, &cm, &e) == 0);
}
