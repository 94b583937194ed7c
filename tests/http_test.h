// SPDX-License-Identifier: MIT
// A plain-socket HTTP/1.1 client for the live-mode tests: one request per
// connection, the whole answer read back.
#ifndef AMPH_HTTP_TEST_H
#define AMPH_HTTP_TEST_H

#include <arpa/inet.h>
#include <netinet/in.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

/* Sends raw bytes to 127.0.0.1:port; returns the whole answer (malloc'd) or NULL. */
static inline char *http_raw(int port, const char *req, size_t reqlen, size_t *got) {
    int fd = socket(AF_INET, SOCK_STREAM, 0);
    struct sockaddr_in sa = {0};
    sa.sin_family = AF_INET;
    sa.sin_port = htons((uint16_t)port);
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd < 0 || connect(fd, (struct sockaddr *)&sa, sizeof sa) != 0) {
        if (fd >= 0) close(fd);
        return NULL;
    }
    struct timeval tv = {60, 0}; /* past the server's 30 s wait for a command */
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    size_t off = 0;
    while (off < reqlen) {
        ssize_t n = send(fd, req + off, reqlen - off, MSG_NOSIGNAL);
        if (n <= 0) break;
        off += (size_t)n;
    }
    shutdown(fd, SHUT_WR);
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    for (;;) {
        if (n + 1 >= cap) buf = realloc(buf, cap *= 2);
        ssize_t k = recv(fd, buf + n, cap - 1 - n, 0);
        if (k <= 0) break;
        n += (size_t)k;
    }
    buf[n] = '\0';
    close(fd);
    if (got) *got = n;
    return buf;
}

/* One request to 127.0.0.1:port (host NULL: that, with the port; token NULL:
   none); the status, and the body into *answer (malloc'd, may be NULL). */
static inline int http_request(int port, const char *token, const char *method, const char *path, const char *host,
                               const char *origin, const char *body, char **answer) {
    static _Thread_local char req[1 << 17];
    char hostbuf[64];
    if (!host) {
        snprintf(hostbuf, sizeof hostbuf, "127.0.0.1:%d", port);
        host = hostbuf;
    }
    const size_t blen = body ? strlen(body) : 0;
    int w = snprintf(req, sizeof req,
                     "%s %s%s%s HTTP/1.1\r\nHost: %s\r\n%s%s%sConnection: close\r\nContent-Length: %zu\r\n\r\n%s",
                     method, path, token ? (strchr(path, '?') ? "&token=" : "?token=") : "", token ? token : "", host,
                     origin ? "Origin: " : "", origin ? origin : "", origin ? "\r\n" : "", blen, body ? body : "");
    char *r = http_raw(port, req, (size_t)w, NULL);
    int status = -1;
    if (r) sscanf(r, "HTTP/1.%*d %d", &status);
    if (answer) {
        char *b = r ? strstr(r, "\r\n\r\n") : NULL;
        *answer = b ? strdup(b + 4) : NULL;
    }
    free(r);
    return status;
}

#endif
