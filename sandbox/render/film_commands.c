// SPDX-License-Identifier: MIT
// amphibox — the film's console module: `snapshot`, `record` and `caption`,
// and the hooks that keep the past of every run and film it (film.h).
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "console.h"
#include "file_sink.h"
#include "film.h"
#include "montage.h"
#include "png_write.h"
#include "amph_units.h"

static amph_film *film_of(amph_console *c) { return amph_console_module_ctx(c, "film"); }

/* Where the command may write *path (amph_console_output_path), into buf;
   *path then points at it. */
static int output_path(amph_console *c, char **path, char *buf, size_t cap, amph_err *err) {
    if (amph_console_output_path(c, *path, buf, cap, err) != 0) return -1;
    *path = buf;
    return 0;
}

static int cmd_snapshot(amph_console *c, int argc, char **argv, amph_err *err) {
    /* the PNG says how to make it again: the command as it was given */
    char then[4200];
    if (amph_console_command_text(argc, argv, then, sizeof then) != 0) then[0] = '\0';
    char where[4096];
    if (output_path(c, &argv[1], where, sizeof where, err) != 0) return -1;
    if (amph_output_check_extension(argv[1], ".png", "a snapshot is written as a PNG image", err) != 0) return -1;
    amph_sim *s = amph_console_world(c, err);
    if (!s) return -1;
    int w, h;
    char prov[12288];
    if (then[0] && amph_console_provenance(c, then, prov, sizeof prov) == 0) amph_png_set_comment(prov);
    int rc = amph_film_snapshot(film_of(c), s, amph_console_view(c), argv[1], &w, &h, err);
    amph_png_set_comment(NULL);
    if (rc != 0) return -1;
    /* the PNG itself went to standard output for '-': the note goes beside it */
    FILE *note = strcmp(argv[1], "-") ? amph_console_out(c) : amph_console_errout(c);
    fprintf(note, "snapshot: wrote %s (%dx%d, t = %.3f s)\n", argv[1], w, h, amph_sim_time(s));
    return 0;
}

static int record_start(amph_console *c, char *path, amph_err *err) {
    char *words[3] = {"record", "start", path};
    char start[4200];
    if (amph_console_command_text(3, words, start, sizeof start - 2) != 0) start[0] = '\0';
    else strcat(start, "; ");
    char where[4096];
    if (output_path(c, &path, where, sizeof where, err) != 0) return -1;
    if (amph_output_check_extension(path, ".mp4", "a clip is written as an H.264 MP4 video", err) != 0) return -1;
    /* the mark first: it builds the world if there is none, which the clip's
       first frame shows */
    const size_t mark = amph_console_recipe_mark(c);
    if (amph_film_start(film_of(c), amph_console_view(c), path, err) != 0) return -1;
    amph_film_set_mark(film_of(c), mark, start); /* `record start FILE; ` as given */
    return 0;
}

/* The clip's provenance tag: the console's record with `record start FILE;`
   where the clip began, then `record stop`. */
static void tag_clip(amph_console *c, amph_film *f) {
    char prov[12288];
    if (amph_console_provenance_at(c, amph_film_mark(f), amph_film_start_text(f), "record stop", prov, sizeof prov) == 0)
        amph_film_set_comment(f, prov);
}

static int record_stop(amph_console *c, amph_err *err) {
    amph_film *f = film_of(c);
    char path[4096];
    snprintf(path, sizeof path, "%s", amph_film_path(f));
    long frames = amph_film_frames(f);
    int fps = amph_film_fps(f);
    tag_clip(c, f);
    if (amph_film_stop(f, err) != 0) return -1;
    fprintf(amph_console_out(c), "record: wrote %s (%ld frames, %.2f s at %d fps)\n", path, frames,
            (double)frames / fps, fps);
    return 0;
}

/* Finishes a clip that was left recording and says so in note: "the clip so
   far was kept: PATH (N frames)". One with no frames is removed, and that is
   an error. */
static int keep_clip(amph_film *f, char *note, size_t cap, amph_err *err) {
    long frames = amph_film_frames(f);
    char path[4096];
    snprintf(path, sizeof path, "%s", amph_film_path(f));
    if (amph_film_stop(f, err) != 0) {
        char msg[sizeof err->msg];
        snprintf(msg, sizeof msg, "%s", err->msg);
        return amph_errf(err, "record: %s", msg);
    }
    snprintf(note, cap, "record: clip kept: %s (%ld frame%s)", path, frames, frames == 1 ? "" : "s");
    return 0;
}

static int cmd_record(amph_console *c, int argc, char **argv, amph_err *err) {
    if (argc == 3 && !strcmp(argv[1], "start")) return record_start(c, argv[2], err);
    if (argc == 2 && !strcmp(argv[1], "stop")) return record_stop(c, err);
    if (argc == 3 && !strcmp(argv[1], "stop"))
        return amph_errf(err, "stop takes no arguments, got '%s' (a clip named 'stop' would need .mp4)",
                         argv[2]);
    if (argc == 3) {
        double seconds;
        if (amph_value_parse(argv[2], "SECONDS", "s", &seconds, err) != 0) return -1;
        if (!(seconds > 0.0)) return amph_errf(err, "SECONDS must be a positive time, got %g s", seconds);
        if (record_start(c, argv[1], err) != 0) return -1;
        if (amph_console_run(c, seconds, err) != 0) {
            /* what was filmed up to the failure (or Ctrl-C) is kept, as a
               clip left open by `record start` would be */
            char why[sizeof err->msg];
            snprintf(why, sizeof why, "%s", err->msg);
            char kept[4200];
            amph_err e2;
            tag_clip(c, film_of(c));
            if (keep_clip(film_of(c), kept, sizeof kept, &e2) != 0) return amph_errf(err, "%s; %s", why, e2.msg);
            return amph_errf(err, "%s; %s", why, kept);
        }
        return record_stop(c, err);
    }
    return amph_errf(err, "usage: record start FILE.mp4 | record stop | record FILE.mp4 SECONDS");
}

/* "caption \"TEXT\"; " (console text that sets the caption again), or
   "caption; " for none. 0, or negative when it does not fit. */
static int caption_text(const char *text, char *buf, size_t cap) {
    char *words[2] = {"caption", (char *)text};
    if (amph_console_command_text(text[0] ? 2 : 1, words, buf, cap - 2) != 0) return -1;
    strcat(buf, "; ");
    return 0;
}

/* A record that begins (a world built) sets the caption first, when there is one. */
static int hook_record_state(void *ctx, char *buf, size_t cap) {
    const amph_film *f = ctx;
    const char *text = amph_film_caption(f);
    return text[0] ? caption_text(text, buf, cap) : -1;
}

/* `caption TEXT...`: the words, joined by one blank, on the frames that
   follow; no words clear it. */
static int cmd_caption(amph_console *c, int argc, char **argv, amph_err *err) {
    char text[AMPH_FILM_CAPTION_MAX + 1];
    size_t n = 0;
    for (int i = 1; i < argc; i++) {
        size_t len = strlen(argv[i]), sep = i > 1;
        if (n + sep + len > AMPH_FILM_CAPTION_MAX)
            return amph_errf(err, "the caption is longer than the %d bytes that fit on one line",
                             AMPH_FILM_CAPTION_MAX);
        if (sep) text[n++] = ' ';
        memcpy(text + n, argv[i], len);
        n += len;
    }
    text[n] = '\0';
    if (amph_film_set_caption(film_of(c), text, err) != 0) return -1;
    /* the records of what follows hold it */
    char rec[2 * AMPH_FILM_CAPTION_MAX + 16];
    if (caption_text(text, rec, sizeof rec) == 0) amph_console_record_text(c, rec);
    return 0;
}

/* ---------------------------------------------------------------- side by side */

/// How a case is written, for the messages that refuse one.
#define CASE_EXAMPLE "\"LABEL: NAME VALUE; ...\", e.g. \"fast: motor.omega 40; foot.r1 8mm\""

/* One case "LABEL: NAME VALUE; NAME VALUE ..." onto copies of the console's
   spec and view. The colon is what parts the label from the settings: a
   case without one is refused, not taken whole as a label. */
static int parse_case(amph_console *c, const char *text, amph_montage_case *out, amph_spec *m, amph_err *err) {
    const char *colon = strchr(text, ':');
    if (!colon) return amph_errf(err, "case '%s' has no ':' after its label (a case is " CASE_EXAMPLE ")", text);
    size_t ll = (size_t)(colon - text);
    while (ll > 0 && (text[ll - 1] == ' ' || text[ll - 1] == '\t')) ll--;
    if (ll == 0) return amph_errf(err, "case '%s' has no label (a case is " CASE_EXAMPLE ")", text);
    if (ll >= sizeof out->label) return amph_errf(err, "case label '%.*s' is longer than %zu bytes", (int)ll, text,
                                                  sizeof out->label - 1);
    snprintf(out->label, sizeof out->label, "%.*s", (int)ll, text);
    *m = *amph_console_spec(c);
    out->view = *amph_console_view(c);
    char list[1024];
    if (strlen(colon + 1) >= sizeof list)
        return amph_errf(err, "case '%s': its settings are longer than %zu bytes", out->label, sizeof list - 1);
    snprintf(list, sizeof list, "%s", colon + 1);
    for (char *save = NULL, *set = strtok_r(list, ";", &save); set; set = strtok_r(NULL, ";", &save)) {
        char *words[3] = {NULL, NULL, NULL};
        int nw = 0;
        for (char *s2 = NULL, *w = strtok_r(set, " \t", &s2); w; w = strtok_r(NULL, " \t", &s2)) {
            if (nw == 0 && !strcmp(w, "set")) continue;
            if (nw == 3) break;
            words[nw++] = w;
        }
        if (nw == 0) continue;
        if (nw != 2) return amph_errf(err, "case '%s': '%s' is not NAME VALUE", out->label, words[0]);
        const amph_param *p = amph_console_param_find(c, words[0]);
        if (!p) return amph_errf(err, "case '%s': unknown parameter '%s'", out->label, words[0]);
        const char *dot = strrchr(p->name, '.');
        const int shape = amph_console_param_is_physics(p) && p->kind == AMPH_ENUM && dot && !strcmp(dot, ".shape");
        amph_err e;
        if (shape && amph_param_choice(p, words[1]) == AMPH_SHAPE_FILE)
            return amph_errf(err, "case '%s': %s: give the outline's .foot file instead of 'file'", out->label,
                             p->name);
        if (shape && amph_param_choice(p, words[1]) < 0) {
            if (amph_console_load_foot_file(c, p, words[1], m, &e) != 0)
                return amph_errf(err, "case '%s': %s", out->label, e.msg);
            continue;
        }
        double v;
        if (amph_param_parse(p, words[1], &v, &e) != 0 ||
            amph_param_store(amph_console_param_is_physics(p) ? (void *)m : (void *)&out->view, p, v, &e) != 0)
            return amph_errf(err, "case '%s': %s", out->label, e.msg);
    }
    amph_err e;
    if (amph_compile(m, &out->cm, &e) != 0) return amph_errf(err, "case '%s': %s", out->label, e.msg);
    return 0;
}

/* `side FILE.mp4 SECONDS [settle S] [stack|grid] CASE...` */
static int cmd_side(amph_console *c, int argc, char **argv, amph_err *err) {
    static const char usage[] = "usage: side FILE.mp4 SECONDS [settle S] [stack|grid] \"LABEL: NAME VALUE; ...\" "
                                "(2 to 4 cases)";
    /* the clip says how to make it again: the command as it was given */
    char then[4400];
    if (amph_console_command_text(argc, argv, then, sizeof then) != 0) then[0] = '\0';
    char where[4096];
    if (output_path(c, &argv[1], where, sizeof where, err) != 0) return -1;
    if (argc < 5) return amph_errf(err, "%s", usage);
    const size_t pl = strlen(argv[1]);
    const int still = pl > 4 && !strcmp(argv[1] + pl - 4, ".png");
    if (!still && amph_output_check_extension(argv[1], ".mp4", "side by side is an MP4 clip or a PNG still", err) != 0)
        return -1;
    if (amph_film_recording(film_of(c)))
        return amph_errf(err, "a clip is recording (record stop first): side by side writes its own");
    amph_montage_def def = {amph_console_view(c), AMPH_MONTAGE_AUTO, 0.0, 0.0, NULL};
    if (amph_value_parse(argv[2], "SECONDS", "s", &def.seconds, err) != 0) return -1;
    if (!(def.seconds > 0.0)) return amph_errf(err, "SECONDS must be a positive time, got %g s", def.seconds);
    int i = 3;
    for (; i < argc; i++) {
        if (!strcmp(argv[i], "settle") && i + 1 < argc) {
            if (amph_value_parse(argv[++i], "settle", "s", &def.settle, err) != 0) return -1;
            if (!(def.settle >= 0.0)) return amph_errf(err, "settle must not be negative, got %g s", def.settle);
        } else if (!strcmp(argv[i], "stack")) {
            def.layout = AMPH_MONTAGE_STACK;
        } else if (!strcmp(argv[i], "grid")) {
            def.layout = AMPH_MONTAGE_GRID;
        } else {
            break;
        }
    }
    const int n = argc - i;
    if (n < 2 || n > AMPH_MONTAGE_MAX) return amph_errf(err, "%s; got %d", usage, n);
    amph_montage_case *cases = calloc((size_t)n, sizeof *cases);
    amph_spec *spec = malloc(sizeof *spec);
    if (!cases || !spec) {
        free(cases);
        free(spec);
        return amph_errf(err, "side: out of memory");
    }
    int rc = 0;
    for (int k = 0; k < n && rc == 0; k++) rc = parse_case(c, argv[i + k], &cases[k], spec, err);
    free(spec);
    char prov[16384];
    if (rc == 0 && then[0] && amph_console_provenance(c, then, prov, sizeof prov) == 0) def.comment = prov;
    long frames = 0;
    if (rc == 0) rc = amph_montage_record(&def, cases, n, argv[1], &frames, err);
    free(cases);
    if (rc != 0) return -1;
    const amph_view *v = amph_console_view(c);
    if (still)
        fprintf(amph_console_out(c), "side: wrote %s (%d cases, %dx%d, t = %.3f s)\n", argv[1], n, v->render_width,
                v->render_height, def.settle + def.seconds);
    else
        fprintf(amph_console_out(c), "side: wrote %s (%d cases, %ld frames, %.2f s at %d fps)\n", argv[1], n, frames,
                (double)frames / v->render_fps, v->render_fps);
    return 0;
}

static const amph_command k_film_commands[] = {
    {"snapshot", "FILE.png", "write the current frame as a PNG (render.*, camera.*)", 1, 1, AMPH_ARG_FILE,
     cmd_snapshot, AMPH_CMD_PAGE | AMPH_CMD_WRITES},
    {"record", "start FILE.mp4 | stop | FILE.mp4 SECONDS",
     "film the runs that follow into an H.264 MP4 at record.speed; the short form runs SECONDS", 1, 2,
     AMPH_ARG_FILE, cmd_record, AMPH_CMD_PAGE | AMPH_CMD_WRITES | AMPH_CMD_LONG},
    {"side", "FILE.mp4|FILE.png SECONDS [settle S] [stack|grid] CASE...",
     "film 2 to 4 worlds side by side in lock-step (or a still of them), each CASE \"LABEL: NAME VALUE; ...\"",
     4, 12, AMPH_ARG_FILE, cmd_side, AMPH_CMD_PAGE | AMPH_CMD_READS | AMPH_CMD_WRITES | AMPH_CMD_LONG},
    {"caption", "[TEXT...]", "show TEXT as one line on the stills and clip frames that follow; no TEXT clears it", 0,
     -1, AMPH_ARG_NONE, cmd_caption, AMPH_CMD_PAGE},
};

/* ---------------------------------------------------------------- hooks */

static int hook_run_begin(void *ctx, amph_console *c, const amph_sim *s, amph_err *err) {
    return amph_film_begin_run(ctx, s, amph_console_view(c), err);
}

static void hook_run_end(void *ctx, amph_console *c, const amph_sim *s) { amph_film_end_run(ctx, s); }

static void hook_world_changed(void *ctx) { amph_film_forget(ctx); }

/* At the end of the program, whether it succeeded or a command failed: a
   clip still recording is finished and kept (one with no frames is removed,
   and that is an error), and stderr says so beside any error. */
static int hook_finish(void *ctx, amph_console *c, amph_err *err) {
    amph_film *f = ctx;
    if (!amph_film_recording(f)) return 0;
    char note[4200];
    tag_clip(c, f);
    if (keep_clip(f, note, sizeof note, err) != 0) return -1;
    fprintf(amph_console_errout(c), "%s\n", note);
    fflush(amph_console_errout(c));
    return 0;
}

static void hook_destroy(void *ctx) { amph_film_destroy(ctx); }

int amph_film_register(amph_console *c, amph_err *err) {
    amph_film *f = amph_film_create();
    if (!f) return amph_errf(err, "film: out of memory");
    amph_console_module mod = {
        .name = "film",
        .ctx = f,
        .run_begin = hook_run_begin,
        .step = amph_film_observe,
        .run_end = hook_run_end,
        .world_changed = hook_world_changed,
        .record_state = hook_record_state,
        .finish = hook_finish,
        .destroy = hook_destroy,
    };
    if (amph_console_add_module(c, &mod, err) != 0) {
        amph_film_destroy(f);
        return -1;
    }
    return amph_console_add_commands(c, k_film_commands, sizeof k_film_commands / sizeof k_film_commands[0], err);
}
