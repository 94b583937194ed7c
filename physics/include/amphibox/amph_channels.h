// SPDX-License-Identifier: MIT
// amphibox — the one table of what a state holds, channel by channel (name,
// unit, meaning), from which traces, their CSV header and charts of them are
// made. Each channel is a double of amph_state (amph_sim.h), SI units.
#ifndef AMPH_CHANNELS_H
#define AMPH_CHANNELS_H

#include <stddef.h>

#include "amph_export.h"

#ifdef __cplusplus
extern "C" {
#endif

struct amph_state;

/// One channel: a double field of amph_state.
typedef struct amph_channel {
    const char *name; ///< e.g. "front.fx" (CSV column "front.fx[N]")
    const char *unit; ///< e.g. "N", "m/s", "rad"
    const char *doc;  ///< one line
    size_t offset;    ///< offsetof(amph_state, field)
} amph_channel;

/// Number of channels.
AMPH_API size_t amph_channel_count(void);
/// Channel i (0 <= i < count), or NULL.
AMPH_API const amph_channel *amph_channel_at(size_t i);
/// The channel named name, or NULL.
AMPH_API const amph_channel *amph_channel_find(const char *name);
/// The value of channel ch in st.
AMPH_API double amph_channel_value(const struct amph_state *st, const amph_channel *ch);

/// A column's name in every CSV and array of channels or metrics:
/// "NAME[UNIT]" ("front.fx[N]", "speed[BL/s]"), into buf. Returns buf.
AMPH_API const char *amph_column_label(const char *name, const char *unit, char *buf, size_t cap);

/// Channel ch of the row a + u (b - a) (u >= 1: b's value exactly).
AMPH_API double amph_channel_lerp(const struct amph_state *a, const struct amph_state *b, double u,
                                  const amph_channel *ch);

#ifdef __cplusplus
}
#endif

#endif
