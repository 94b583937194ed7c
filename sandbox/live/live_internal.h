// SPDX-License-Identifier: MIT
// amphibox — live mode's parts and what they share (see live.h): the world's
// thread and its command queue (live.c), the drawing thread and the newest
// JPEG (live_frames.c), the HTTP server (live_http.c) and a growing text
// buffer with JSON escaping (live_text.c).
#ifndef AMPH_LIVE_INTERNAL_H
#define AMPH_LIVE_INTERNAL_H

#include <pthread.h>
#include <stdarg.h>
#include <stddef.h>

#include "amph_error.h"
#include "amph_scene.h"
#include "view.h"

/* ---------------------------------------------------------------- text */

/// A growing NUL-terminated text; `failed` once an allocation failed or it
/// would pass `limit` bytes (then it keeps what it had).
typedef struct live_buf {
    char *s;
    size_t n, cap, limit;
    int failed;
} live_buf;

void live_buf_init(live_buf *b, size_t limit);
void live_buf_free(live_buf *b);
void live_buf_add(live_buf *b, const char *s, size_t n);
void live_buf_puts(live_buf *b, const char *s);
void live_buf_printf(live_buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void live_buf_vprintf(live_buf *b, const char *fmt, va_list ap);
/// s as a JSON string, quotes included (bytes below 0x20 escaped, UTF-8 kept).
void live_buf_json(live_buf *b, const char *s);
/// A number as JSON (null when not finite).
void live_buf_json_num(live_buf *b, double v);
/// Hands the text over (the caller frees it; "" when empty); b is emptied.
char *live_buf_take(live_buf *b);

/* ---------------------------------------------------------------- frames */

/// One compressed frame, shared by reference between the senders.
typedef struct live_blob {
    int refs;            ///< under the frames' lock
    unsigned long seq;   ///< frame number, from 1
    double t;            ///< s, the simulated time the frame shows
    size_t n;            ///< bytes of JPEG
    unsigned char data[];
} live_blob;

/// The drawing thread: it draws the newest scene handed over and keeps the
/// newest JPEG.
typedef struct live_frames {
    pthread_t th;
    int started;
    pthread_mutex_t mu;
    pthread_cond_t scene_cv; ///< a new scene, or stop
    pthread_cond_t jpg_cv;   ///< a new JPEG, or stop
    amph_scene *front;       ///< the newest scene handed over (under mu)
    amph_scene *back;        ///< filled by the world's thread, outside mu
    amph_view view;          ///< the view settings the front scene is drawn with
    unsigned long scene_seq; ///< scenes handed over
    int stop;
    live_blob *jpg;          ///< the newest frame (NULL before the first)
    double fps;              ///< frames drawn per second of wall time, over the last second or so
    long drawn;              ///< frames drawn
    char err[600];           ///< why drawing stopped ("" while it works)
    int ready;               ///< 1 once the context is up, -1 when it failed
} live_frames;

/// Opens the drawing thread with the renderer for view v (its own EGL
/// context); waits until the context is up.
int live_frames_start(live_frames *F, const amph_view *v, amph_err *err);
/// Stops the thread and frees everything.
void live_frames_stop(live_frames *F);
/// Hands F->back (filled by the caller) over to be drawn with v, and takes
/// the scene drawn before as the next F->back. Never waits for a frame.
void live_frames_submit(live_frames *F, const amph_view *v);
/// The newest frame after number `after`, waiting up to timeout_s for one;
/// referenced (live_frames_release it) or NULL (timeout, or stopping).
live_blob *live_frames_newest(live_frames *F, unsigned long after, double timeout_s);
/// Drops a reference taken by live_frames_newest.
void live_frames_release(live_frames *F, live_blob *b);
/// Wakes every sender waiting for a frame (stopping).
void live_frames_wake(live_frames *F);

/* ---------------------------------------------------------------- the world's thread */

struct amph_live;

/// What the page asks the world's thread for.
typedef enum live_job_kind {
    LIVE_JOB_CMD = 0,  ///< a line of commands from the page: its output as JSON
    LIVE_JOB_PARAMS,   ///< every parameter as JSON
    LIVE_JOB_FOOT_GET, ///< one foot's outline as JSON
    LIVE_JOB_FOOT_SET, ///< an outline (.foot text) for one foot or both
    LIVE_JOB_SCRIPT,   ///< the log as a script (text)
} live_job_kind;

/// Runs a job on the world's thread and waits for it: *body gets the answer
/// (malloc'd; JSON, or text for the script) and the return is an HTTP status
/// (200, or 503 when the queue is full or live mode is stopping, 504 when it
/// took too long). foot: 0 front, 1 hind, -1 both.
int live_run_job(struct amph_live *L, live_job_kind kind, const char *text, int foot, char **body);
/// The page's Stop: asks the command the world runs now (from the page or
/// the console) to stop at its next step, as Ctrl-C at the console does.
/// 1 when one was running (its first line in what), 0 when none was.
int live_stop_job(struct amph_live *L, char *what, size_t cap);
/// The state line of /api/state, as JSON.
void live_state_json(struct amph_live *L, live_buf *b);
/// The token every request must carry (32 hex digits).
const char *live_token(const struct amph_live *L);
/// The drawing thread.
live_frames *live_frames_of(struct amph_live *L);
/// Counts the clients watching the stream (delta +1 or -1).
void live_clients_add(struct amph_live *L, int delta);

/* ---------------------------------------------------------------- HTTP */

typedef struct live_http live_http;

/// Serves the page and its API on addr:port (port 0: a free one). Requests
/// must name it in their Host header: a loopback name, the bound address,
/// the name given (host, "" for none) or, bound to 0.0.0.0, an address of
/// one of the machine's interfaces; each with the port.
int live_http_start(live_http **out, struct amph_live *L, const char *addr, const char *host, int port, amph_err *err);
/// The port it listens on.
int live_http_port(const live_http *h);
/// Stops serving (closes every connection) and frees h; NULL is accepted.
void live_http_stop(live_http *h);

#endif
