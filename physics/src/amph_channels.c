// SPDX-License-Identifier: MIT
// amphibox — the channel table: every quantity of a state a trace writes.
#include "amph_channels.h"

#include <stdio.h>
#include <string.h>

#include "amph_sim.h"

#define CH(name, unit, field, doc) {name, unit, doc, offsetof(amph_state, field)}
#define FOOT(f, F)                                                                                            \
    CH(f ".x", "m", F.px, "x of the point the " f " foot's water forces act at (out of it: its leg's end)"),      \
    CH(f ".y", "m", F.py, "height of that point"),                                                              \
    CH(f ".vx", "m/s", F.vx, "its horizontal velocity (the water is still)"),                                   \
    CH(f ".vy", "m/s", F.vy, "its vertical velocity"),                                                          \
    CH(f ".y_low", "m", F.y_low, "height of the foot's lowest point above the waterline (below 0: its depth)"), \
    CH(f ".fx_drag", "N", F.fx_drag, "horizontal drag, eqs 38-39"),                                             \
    CH(f ".fx_lift", "N", F.fx_lift, "lift, eq 40"),                                                            \
    CH(f ".fy_buoy", "N", F.fy_buoy, "buoyancy, eqs 42-43"),                                                    \
    CH(f ".fy_drag", "N", F.fy_drag, "vertical drag, eqs 44-45"),                                               \
    CH(f ".fy_added", "N", F.fy_added, "added-mass force, eq 22 (water.added_mass; potential: its own, vertical)"), \
    CH(f ".fx_added", "N", F.fx_added, "potential model: the added mass's horizontal force"),                  \
    CH(f ".fx_rad", "N", F.fx_rad, "potential model: wave damping, horizontal"),                               \
    CH(f ".fy_rad", "N", F.fy_rad, "potential model: wave damping, vertical"),                                 \
    CH(f ".fx_drift", "N", F.fx_drift, "potential model: mean push of the radiated waves"),                    \
    CH(f ".fx", "N", F.fx, "horizontal water force: fx_drag + fx_lift + fx_rad + fx_drift + fx_added"),         \
    CH(f ".fy", "N", F.fy, "vertical water force: fy_buoy + fy_drag + fy_rad + fy_added"),                      \
    CH(f ".contact", "-", F.contact, "on the ground: 0 flight, 1 stick, 2 slip"),                               \
    CH(f ".slide", "m/s", F.slide, "sliding speed along the ground where it touches"),                          \
    CH(f ".wet", "-", F.wet, "1 while wet (in the water, or less than foot.dry_time out of it)")

static const amph_channel k_channels[] = {
    CH("t", "s", t, "simulated time"),
    CH("com_x", "m", com_x, "centre of mass of the whole robot, forward"),
    CH("com_y", "m", com_y, "its height above the waterline"),
    CH("com_vx", "m/s", com_vx, "its forward velocity"),
    CH("com_vy", "m/s", com_vy, "its vertical velocity"),
    CH("pitch", "rad", pitch, "body angle, + nose up"),
    CH("rotor_angle", "rad", rotor_angle, "eccentric angle relative to the body, unwrapped"),
    CH("rotor_speed", "rad/s", rotor_speed, "eccentric speed relative to the body"),
    CH("motor_torque", "N*m", motor_torque, "torque of the motor on the eccentric"),
    CH("motor_power", "W", motor_power, "motor torque times relative speed"),
    CH("tether_fx", "N", tether_fx, "the tether's horizontal pull on the robot (0 without one)"),
    FOOT("front", front),
    FOOT("hind", hind),
};

size_t amph_channel_count(void) { return sizeof k_channels / sizeof k_channels[0]; }

const amph_channel *amph_channel_at(size_t i) { return i < amph_channel_count() ? &k_channels[i] : NULL; }

const amph_channel *amph_channel_find(const char *name) {
    for (size_t i = 0; i < amph_channel_count(); i++)
        if (!strcmp(k_channels[i].name, name)) return &k_channels[i];
    return NULL;
}

double amph_channel_value(const amph_state *st, const amph_channel *ch) {
    return *(const double *)((const char *)st + ch->offset);
}

const char *amph_column_label(const char *name, const char *unit, char *buf, size_t cap) {
    snprintf(buf, cap, "%s[%s]", name, unit);
    return buf;
}

double amph_channel_lerp(const amph_state *a, const amph_state *b, double u, const amph_channel *ch) {
    const double vb = amph_channel_value(b, ch);
    if (u >= 1.0) return vb;
    const double va = amph_channel_value(a, ch);
    return va + u * (vb - va);
}

void amph_sampler_begin(amph_sampler *g, double rate) {
    memset(g, 0, sizeof *g);
    g->rate = rate > 0.0 ? rate : 0.0;
}

int amph_sampler_add(amph_sampler *g, const amph_state *st, amph_row_fn row, void *ctx, amph_err *err) {
    if (!g->have_prev) {
        /* the first state is a row, and the rate's grid starts there */
        g->t_origin = st->t;
        g->k_next = 1;
        g->prev = *st;
        g->have_prev = 1;
        return row(ctx, st, st, 1.0, err);
    }
    if (g->rate <= 0.0) {
        g->prev = *st;
        return row(ctx, st, st, 1.0, err);
    }
    /* rows at exact times on the grid, each between the two steps around it */
    for (;;) {
        const double t = g->t_origin + (double)g->k_next / g->rate;
        if (t > st->t + 1e-9 * (st->t - g->prev.t)) break;
        const double u = (t - g->prev.t) / (st->t - g->prev.t);
        if (row(ctx, &g->prev, st, u < 1.0 ? u : 1.0, err) < 0) return -1;
        g->k_next++;
    }
    g->prev = *st;
    return 0;
}
