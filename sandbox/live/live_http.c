// SPDX-License-Identifier: MIT
// amphibox — live mode's HTTP server (libmicrohttpd, a thread per
// connection): the page, the MJPEG stream and the JSON API (see live.h and
// the user guide). Every request must carry the token and name this server in
// its Host header (and in Origin, when it sends one); bodies are at most
// 64 KiB; what the page asks of the world runs on the world's thread.
#include <arpa/inet.h>
#include <ifaddrs.h>
#include <errno.h>
#include <netinet/in.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <microhttpd.h>
#include <pthread.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "amph_clock.h"

#include "live_internal.h"

/// Largest request body (a command line, a foot outline), bytes.
#define MAX_BODY (64u << 10)
/// Most connections at once.
#define MAX_CONNECTIONS 64
/// Most connections at once that have not yet shown the token: a new one
/// past it closes the oldest of them, so a client that holds sockets open
/// with requests that never end (slowloris) cannot keep a real one out.
#define MAX_PENDING 16
/// Seconds a connection has to show the token (a whole request's headers)
/// from when it opened; MHD's own timeout counts idle time only, which a
/// byte every few seconds resets.
#define REQUEST_DEADLINE_S 5.0

/// The page (assets/live/index.html, embedded at build time).
extern const char amph_live_page[];

/// One open connection, from accept to close (MHD's socket context).
typedef struct conn_rec {
    int fd;
    double opened;  ///< s, amph_clock_seconds
    int authed;     ///< 1 once a request on it carried the token
    int dropped;    ///< 1 once shut down by us (past the deadline, or the oldest pending)
    int linked;     ///< in the list
    struct conn_rec *prev, *next;
} conn_rec;

struct live_http {
    struct MHD_Daemon *d;
    struct amph_live *L;
    int port;
    char addr[64];
    char host[256];     ///< a name given with `live start ... host NAME` ("" none)
    char ifaddrs[16][64]; ///< bound to 0.0.0.0: the machine's IPv4 addresses when it started
    int nifaddrs;
    volatile int stopping;
    /* the connections (under mu), oldest first, and the reaper that drops
       those past REQUEST_DEADLINE_S without the token */
    pthread_mutex_t mu;
    pthread_cond_t cv;
    conn_rec *head, *tail;
    int npending, reaper_stop, reaper_started;
    pthread_t reaper;
    long dropped;   ///< connections dropped without the token, so far
};

typedef struct request {
    live_buf body;
    int too_big;
} request;

typedef struct stream {
    live_http *H;
    live_blob *b;
    size_t off;
    char head[192];
    size_t head_n;
    unsigned long seq;
} stream;

static void quiet_log(void *cls, const char *fmt, va_list ap) {
    (void)cls;
    (void)fmt;
    (void)ap;
}

static enum MHD_Result send_body(struct MHD_Connection *conn, unsigned status, char *body, const char *type) {
    struct MHD_Response *r = MHD_create_response_from_buffer(strlen(body), body, MHD_RESPMEM_MUST_FREE);
    if (!r) {
        free(body);
        return MHD_NO;
    }
    MHD_add_response_header(r, "Content-Type", type);
    MHD_add_response_header(r, "Cache-Control", "no-store");
    MHD_add_response_header(r, "X-Content-Type-Options", "nosniff");
    enum MHD_Result ok = MHD_queue_response(conn, status, r);
    MHD_destroy_response(r);
    return ok;
}

static enum MHD_Result send_error(struct MHD_Connection *conn, unsigned status, const char *msg) {
    live_buf b;
    live_buf_init(&b, 4096);
    live_buf_puts(&b, "{\"ok\":false,\"err\":");
    live_buf_json(&b, msg);
    live_buf_puts(&b, "}");
    return send_body(conn, status, live_buf_take(&b), "application/json");
}

/* Constant-time comparison of the token. */
static int token_ok(const char *given, const char *want) {
    if (!given) return 0;
    size_t n = strlen(want);
    if (strlen(given) != n) return 0;
    unsigned char diff = 0;
    for (size_t i = 0; i < n; i++) diff |= (unsigned char)(given[i] ^ want[i]);
    return diff == 0;
}

/* The Host header names this server, with its port: a loopback name, the
   address it was bound to, a name given with `live start ... host NAME`,
   or, bound to every address, one of the machine's own. Anything else (a
   DNS name pointing here from another site, say) is refused: the token is
   not the only guard. */
static int host_ok(const live_http *H, const char *host) {
    if (!host) return 0;
    char want[320];
    const char *names[] = {"127.0.0.1", "localhost", "[::1]", H->addr, H->host};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        if (!names[i][0] || !strcmp(names[i], "0.0.0.0")) continue;
        snprintf(want, sizeof want, "%s:%d", names[i], H->port);
        if (!strcasecmp(host, want)) return 1;
    }
    for (int i = 0; i < H->nifaddrs; i++) {
        snprintf(want, sizeof want, "%s:%d", H->ifaddrs[i], H->port);
        if (!strcmp(host, want)) return 1;
    }
    return 0;
}

/* 0 when the request may go on, else an HTTP status and why. */
static unsigned check(live_http *H, struct MHD_Connection *conn, const char **why) {
    const char *host = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Host");
    if (!host_ok(H, host)) {
        *why = "wrong Host header: this server answers to 127.0.0.1 or localhost with its port, the address it is "
               "bound to, or a name given with live start ... host NAME";
        return MHD_HTTP_MISDIRECTED_REQUEST;
    }
    const char *origin = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Origin");
    if (origin) {
        char want[160];
        snprintf(want, sizeof want, "http://%s", host);
        if (strcasecmp(origin, want) != 0) {
            *why = "a page from another origin may not use this server";
            return MHD_HTTP_FORBIDDEN;
        }
    }
    const char *tok = MHD_lookup_connection_value(conn, MHD_GET_ARGUMENT_KIND, "token");
    if (!tok) tok = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "X-Amph-Token");
    if (!token_ok(tok, live_token(H->L))) {
        *why = tok ? "wrong token: use the URL that live start printed" : "no token: use the URL that live start printed";
        return MHD_HTTP_FORBIDDEN;
    }
    return 0;
}

/* ---------------------------------------------------------------- connections */

/* Shuts a pending connection down (its own thread then sees the end and
   closes it); under H->mu. MHD tells us it closed before it closes the
   socket, so the descriptor is still this connection's. */
static void drop(live_http *H, conn_rec *r) {
    if (r->dropped || r->authed) return;
    r->dropped = 1;
    H->npending--;
    H->dropped++;
    shutdown(r->fd, SHUT_RDWR);
}

static void on_connection(void *cls, struct MHD_Connection *conn, void **socket_context,
                          enum MHD_ConnectionNotificationCode code) {
    live_http *H = cls;
    if (code == MHD_CONNECTION_NOTIFY_STARTED) {
        const union MHD_ConnectionInfo *fi = MHD_get_connection_info(conn, MHD_CONNECTION_INFO_CONNECTION_FD);
        conn_rec *r = calloc(1, sizeof *r);
        *socket_context = r;
        if (!r || !fi) return;
        r->fd = fi->connect_fd;
        r->opened = amph_clock_seconds();
        pthread_mutex_lock(&H->mu);
        /* too many without the token: the oldest of them goes */
        for (conn_rec *o = H->head; o && H->npending >= MAX_PENDING; o = o->next) drop(H, o);
        r->prev = H->tail;
        if (H->tail)
            H->tail->next = r;
        else
            H->head = r;
        H->tail = r;
        r->linked = 1;
        H->npending++;
        pthread_mutex_unlock(&H->mu);
    } else if (code == MHD_CONNECTION_NOTIFY_CLOSED) {
        conn_rec *r = *socket_context;
        *socket_context = NULL;
        if (!r) return;
        if (r->linked) {
            pthread_mutex_lock(&H->mu);
            if (!r->authed && !r->dropped) H->npending--;
            if (r->prev)
                r->prev->next = r->next;
            else if (H->head == r)
                H->head = r->next;
            if (r->next)
                r->next->prev = r->prev;
            else if (H->tail == r)
                H->tail = r->prev;
            pthread_mutex_unlock(&H->mu);
        }
        free(r);
    }
}

/* A request on conn carried the token: it is no longer pending. */
static void authed(live_http *H, struct MHD_Connection *conn) {
    const union MHD_ConnectionInfo *ci = MHD_get_connection_info(conn, MHD_CONNECTION_INFO_SOCKET_CONTEXT);
    conn_rec *r = ci ? ci->socket_context : NULL;
    if (!r) return;
    pthread_mutex_lock(&H->mu);
    if (!r->authed && !r->dropped) H->npending--;
    r->authed = 1;
    pthread_mutex_unlock(&H->mu);
}

/* Every 0.2 s: a connection open longer than REQUEST_DEADLINE_S without
   the token is dropped. */
static void *reaper_main(void *arg) {
    live_http *H = arg;
    pthread_mutex_lock(&H->mu);
    while (!H->reaper_stop) {
        const double now = amph_clock_seconds();
        for (conn_rec *r = H->head; r; r = r->next)
            if (!r->authed && !r->dropped && now - r->opened > REQUEST_DEADLINE_S) drop(H, r);
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        ts.tv_nsec += 200000000L;
        if (ts.tv_nsec >= 1000000000L) {
            ts.tv_sec++;
            ts.tv_nsec -= 1000000000L;
        }
        pthread_cond_timedwait(&H->cv, &H->mu, &ts);
    }
    pthread_mutex_unlock(&H->mu);
    return NULL;
}

/* ---------------------------------------------------------------- stream */

static ssize_t stream_read(void *cls, uint64_t pos, char *buf, size_t max) {
    (void)pos;
    stream *st = cls;
    live_frames *F = live_frames_of(st->H->L);
    for (;;) {
        if (st->b) {
            const size_t total = st->head_n + st->b->n + 2;
            if (st->off < total) {
                size_t n = 0;
                while (n < max && st->off < total) {
                    size_t k;
                    if (st->off < st->head_n) {
                        k = st->head_n - st->off;
                        if (k > max - n) k = max - n;
                        memcpy(buf + n, st->head + st->off, k);
                    } else if (st->off < st->head_n + st->b->n) {
                        k = st->head_n + st->b->n - st->off;
                        if (k > max - n) k = max - n;
                        memcpy(buf + n, st->b->data + (st->off - st->head_n), k);
                    } else {
                        k = total - st->off;
                        if (k > max - n) k = max - n;
                        memcpy(buf + n, "\r\n" + (st->off - st->head_n - st->b->n), k);
                    }
                    n += k;
                    st->off += k;
                }
                return (ssize_t)n;
            }
            live_frames_release(F, st->b);
            st->b = NULL;
        }
        if (st->H->stopping) return MHD_CONTENT_READER_END_OF_STREAM;
        /* the newest frame only: a slow client skips the ones it missed */
        live_blob *b = live_frames_newest(F, st->seq, 1.0);
        if (!b) {
            if (st->H->stopping || F->stop) return MHD_CONTENT_READER_END_OF_STREAM;
            continue;
        }
        st->b = b;
        st->seq = b->seq;
        st->off = 0;
        st->head_n = (size_t)snprintf(st->head, sizeof st->head,
                                      "--amphframe\r\nContent-Type: image/jpeg\r\nContent-Length: %zu\r\n"
                                      "X-Sim-Time: %.6f\r\n\r\n",
                                      b->n, b->t);
    }
}

static void stream_free(void *cls) {
    stream *st = cls;
    live_frames_release(live_frames_of(st->H->L), st->b);
    live_clients_add(st->H->L, -1);
    free(st);
}

static enum MHD_Result send_stream(live_http *H, struct MHD_Connection *conn) {
    stream *st = calloc(1, sizeof *st);
    if (!st) return send_error(conn, MHD_HTTP_INTERNAL_SERVER_ERROR, "out of memory");
    st->H = H;
    struct MHD_Response *r = MHD_create_response_from_callback(MHD_SIZE_UNKNOWN, 32 * 1024, stream_read, st, stream_free);
    if (!r) {
        free(st);
        return MHD_NO;
    }
    live_clients_add(H->L, +1);
    MHD_add_response_header(r, "Content-Type", "multipart/x-mixed-replace; boundary=amphframe");
    MHD_add_response_header(r, "Cache-Control", "no-store");
    enum MHD_Result ok = MHD_queue_response(conn, MHD_HTTP_OK, r);
    MHD_destroy_response(r);
    return ok;
}

static enum MHD_Result send_frame(live_http *H, struct MHD_Connection *conn) {
    live_frames *F = live_frames_of(H->L);
    live_blob *b = live_frames_newest(F, 0, 2.0);
    if (!b) return send_error(conn, MHD_HTTP_SERVICE_UNAVAILABLE, "no frame yet");
    struct MHD_Response *r = MHD_create_response_from_buffer(b->n, b->data, MHD_RESPMEM_MUST_COPY);
    live_frames_release(F, b);
    if (!r) return MHD_NO;
    MHD_add_response_header(r, "Content-Type", "image/jpeg");
    MHD_add_response_header(r, "Cache-Control", "no-store");
    enum MHD_Result ok = MHD_queue_response(conn, MHD_HTTP_OK, r);
    MHD_destroy_response(r);
    return ok;
}

/* ---------------------------------------------------------------- routes */

static int foot_arg(struct MHD_Connection *conn, int both_ok) {
    const char *f = MHD_lookup_connection_value(conn, MHD_GET_ARGUMENT_KIND, "foot");
    if (!f || !strcmp(f, "front")) return 0;
    if (!strcmp(f, "hind")) return 1;
    if (both_ok && !strcmp(f, "both")) return -1;
    return -2;
}

static enum MHD_Result job(live_http *H, struct MHD_Connection *conn, live_job_kind kind, const char *text, int foot,
                           const char *type) {
    char *body = NULL;
    int status = live_run_job(H->L, kind, text, foot, &body);
    return send_body(conn, (unsigned)status, body, status == 200 ? type : "application/json");
}

static enum MHD_Result route(live_http *H, struct MHD_Connection *conn, const char *url, int post, request *rq) {
    const char *json = "application/json";
    if (!strcmp(url, "/") || !strcmp(url, "/index.html")) {
        if (post) return send_error(conn, MHD_HTTP_METHOD_NOT_ALLOWED, "GET only");
        struct MHD_Response *r =
            MHD_create_response_from_buffer(strlen(amph_live_page), (void *)amph_live_page, MHD_RESPMEM_PERSISTENT);
        if (!r) return MHD_NO;
        MHD_add_response_header(r, "Content-Type", "text/html; charset=utf-8");
        MHD_add_response_header(r, "Cache-Control", "no-store");
        MHD_add_response_header(r, "Referrer-Policy", "no-referrer");
        MHD_add_response_header(r, "X-Frame-Options", "DENY");
        MHD_add_response_header(r, "Content-Security-Policy",
                                "default-src 'self'; img-src 'self' blob: data:; style-src 'unsafe-inline'; "
                                "script-src 'unsafe-inline'; connect-src 'self'; frame-ancestors 'none'");
        enum MHD_Result ok = MHD_queue_response(conn, MHD_HTTP_OK, r);
        MHD_destroy_response(r);
        return ok;
    }
    if (!strcmp(url, "/stream.mjpg") || !strcmp(url, "/frame.jpg") || !strcmp(url, "/api/state") ||
        !strcmp(url, "/api/params") || !strcmp(url, "/api/script")) {
        if (post) return send_error(conn, MHD_HTTP_METHOD_NOT_ALLOWED, "GET only");
        if (!strcmp(url, "/stream.mjpg")) return send_stream(H, conn);
        if (!strcmp(url, "/frame.jpg")) return send_frame(H, conn);
        if (!strcmp(url, "/api/params")) return job(H, conn, LIVE_JOB_PARAMS, NULL, 0, json);
        if (!strcmp(url, "/api/script")) return job(H, conn, LIVE_JOB_SCRIPT, NULL, 0, "text/plain; charset=utf-8");
        live_buf b;
        live_buf_init(&b, 1u << 16);
        live_state_json(H->L, &b);
        return send_body(conn, MHD_HTTP_OK, live_buf_take(&b), json);
    }
    if (!strcmp(url, "/api/cmd")) {
        if (!post) return send_error(conn, MHD_HTTP_METHOD_NOT_ALLOWED, "POST a line of commands");
        const char *text = rq->body.s ? rq->body.s : "";
        if (strlen(text) != rq->body.n) return send_error(conn, MHD_HTTP_BAD_REQUEST, "the body holds a NUL byte");
        return job(H, conn, LIVE_JOB_CMD, text, 0, json);
    }
    if (!strcmp(url, "/api/stop")) {
        if (!post) return send_error(conn, MHD_HTTP_METHOD_NOT_ALLOWED, "POST to stop the running command");
        /* here, on this connection's thread: the world is busy with what it stops */
        char what[256];
        const int stopped = live_stop_job(H->L, what, sizeof what);
        live_buf b;
        live_buf_init(&b, 4096);
        live_buf_printf(&b, "{\"ok\":true,\"stopped\":%s,\"job\":", stopped ? "true" : "false");
        live_buf_json(&b, what);
        live_buf_puts(&b, "}");
        return send_body(conn, MHD_HTTP_OK, live_buf_take(&b), json);
    }
    if (!strcmp(url, "/api/foot")) {
        int foot = foot_arg(conn, post);
        if (foot == -2) return send_error(conn, MHD_HTTP_BAD_REQUEST, post ? "foot= front, hind or both" : "foot= front or hind");
        if (!post) return job(H, conn, LIVE_JOB_FOOT_GET, NULL, foot, json);
        const char *text = rq->body.s ? rq->body.s : "";
        if (strlen(text) != rq->body.n) return send_error(conn, MHD_HTTP_BAD_REQUEST, "the body holds a NUL byte");
        return job(H, conn, LIVE_JOB_FOOT_SET, text, foot, json);
    }
    return send_error(conn, MHD_HTTP_NOT_FOUND, "no such page");
}

static enum MHD_Result handler(void *cls, struct MHD_Connection *conn, const char *url, const char *method,
                               const char *version, const char *upload, size_t *upload_size, void **con_cls) {
    (void)version;
    live_http *H = cls;
    request *rq = *con_cls;
    const int post = !strcmp(method, "POST");
    if (!rq) {
        if (!post && strcmp(method, "GET") && strcmp(method, "HEAD"))
            return send_error(conn, MHD_HTTP_METHOD_NOT_ALLOWED, "GET or POST only");
        const char *why = "";
        unsigned st = check(H, conn, &why);
        if (st) return send_error(conn, st, why);
        authed(H, conn);
        rq = calloc(1, sizeof *rq);
        if (!rq) return MHD_NO;
        live_buf_init(&rq->body, MAX_BODY + 1);
        *con_cls = rq;
        if (post) return MHD_YES; /* the body comes next */
    }
    if (post && *upload_size) {
        if (!rq->too_big) {
            live_buf_add(&rq->body, upload, *upload_size);
            if (rq->body.failed) rq->too_big = 1;
        }
        *upload_size = 0;
        return MHD_YES;
    }
    if (rq->too_big) return send_error(conn, MHD_HTTP_CONTENT_TOO_LARGE, "the body is larger than 64 KiB");
    if (H->stopping) return send_error(conn, MHD_HTTP_SERVICE_UNAVAILABLE, "live mode is stopping");
    return route(H, conn, url, post, rq);
}

static void completed(void *cls, struct MHD_Connection *conn, void **con_cls, enum MHD_RequestTerminationCode toe) {
    (void)cls;
    (void)conn;
    (void)toe;
    request *rq = *con_cls;
    if (!rq) return;
    live_buf_free(&rq->body);
    free(rq);
    *con_cls = NULL;
}

static void stop_reaper(live_http *H) {
    if (!H->reaper_started) return;
    pthread_mutex_lock(&H->mu);
    H->reaper_stop = 1;
    pthread_cond_signal(&H->cv);
    pthread_mutex_unlock(&H->mu);
    pthread_join(H->reaper, NULL);
    H->reaper_started = 0;
    pthread_cond_destroy(&H->cv);
    pthread_mutex_destroy(&H->mu);
}

int live_http_start(live_http **out, struct amph_live *L, const char *addr, const char *host, int port, amph_err *err) {
    *out = NULL;
    struct sockaddr_in sa;
    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_port = htons((uint16_t)port);
    if (inet_pton(AF_INET, addr, &sa.sin_addr) != 1)
        return amph_errf(err, "bind: '%s' is not an IPv4 address (for example 127.0.0.1, or 0.0.0.0 for every one)",
                         addr);
    live_http *H = calloc(1, sizeof *H);
    if (!H) return amph_errf(err, "out of memory");
    H->L = L;
    snprintf(H->addr, sizeof H->addr, "%s", addr);
    snprintf(H->host, sizeof H->host, "%s", host ? host : "");
    if (!strcmp(addr, "0.0.0.0")) {
        /* every address: the machine's own, as they are now */
        struct ifaddrs *ifs = NULL;
        if (getifaddrs(&ifs) == 0) {
            for (struct ifaddrs *i = ifs; i && H->nifaddrs < 16; i = i->ifa_next)
                if (i->ifa_addr && i->ifa_addr->sa_family == AF_INET &&
                    inet_ntop(AF_INET, &((struct sockaddr_in *)i->ifa_addr)->sin_addr, H->ifaddrs[H->nifaddrs],
                              sizeof H->ifaddrs[0]))
                    H->nifaddrs++;
            freeifaddrs(ifs);
        }
    }
    pthread_mutex_init(&H->mu, NULL);
    pthread_cond_init(&H->cv, NULL);
    if (pthread_create(&H->reaper, NULL, reaper_main, H) != 0) {
        pthread_cond_destroy(&H->cv);
        pthread_mutex_destroy(&H->mu);
        free(H);
        return amph_errf(err, "cannot start the connection reaper's thread");
    }
    H->reaper_started = 1;
    /* the socket is ours, bound and listening before any connection's thread
       starts, so that the port those threads check the Host against is
       known (port 0: the one the system gave) before the first request */
    int ls = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const int one = 1;
    socklen_t sl = sizeof sa;
    if (ls < 0 || setsockopt(ls, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0 ||
        bind(ls, (struct sockaddr *)&sa, sizeof sa) != 0 || listen(ls, 64) != 0 ||
        getsockname(ls, (struct sockaddr *)&sa, &sl) != 0) {
        int e = errno;
        if (ls >= 0) close(ls);
        stop_reaper(H);
        free(H);
        return amph_errf(err, "cannot listen on %s:%d: %s", addr, port, strerror(e));
    }
    H->port = ntohs(sa.sin_port);
    errno = 0;
    H->d = MHD_start_daemon(MHD_USE_THREAD_PER_CONNECTION | MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_ERROR_LOG,
                            (uint16_t)H->port, NULL, NULL, handler, H, MHD_OPTION_LISTEN_SOCKET, ls,
                            MHD_OPTION_CONNECTION_LIMIT, (unsigned)MAX_CONNECTIONS, MHD_OPTION_CONNECTION_TIMEOUT,
                            (unsigned)60, MHD_OPTION_NOTIFY_COMPLETED, completed, NULL, MHD_OPTION_NOTIFY_CONNECTION,
                            on_connection, H, MHD_OPTION_EXTERNAL_LOGGER, quiet_log, NULL, MHD_OPTION_END);
    if (!H->d) {
        int e = errno;
        close(ls);
        stop_reaper(H);
        free(H);
        return amph_errf(err, "cannot serve on %s:%d: %s", addr, port, e ? strerror(e) : "refused");
    }
    *out = H;
    return 0;
}

int live_http_port(const live_http *h) { return h ? h->port : 0; }

void live_http_stop(live_http *h) {
    if (!h) return;
    h->stopping = 1;
    MHD_stop_daemon(h->d);
    stop_reaper(h);
    free(h);
}
