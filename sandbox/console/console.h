// SPDX-License-Identifier: MIT
// amphibox — the command console: Quake-style commands and parameters in one
// namespace, driving one spec (the physics parameter table), the view
// settings, the model compiled from the spec and one lazily built world.
//
//   amph_console *c = amph_console_create(stdout, stderr);
//   amph_console_exec(c, "set foot.r1 10mm; run 2; metrics", "-c");
//   amph_console_destroy(c);
//
// An instance struct (no globals), so a program or a test may hold several.
// Modules register their commands (Quake's Cmd_AddCommand: one table row per
// command, so help and completion stay generated) and their hooks: the
// console's own core commands and `sweep` come with every console; the
// program adds the film's (`snapshot`, `record`) where it was built with a
// renderer. A run calls each module's step observer after every step. This
// library links no GL, EGL or libav.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error. amph_console_exec prints its own errors, one line each, to
// the console's error stream; the others fill *err and print nothing, except
// that errors inside a sourced file are printed where they happen and reported
// as AMPH_CONSOLE_REPORTED.
#ifndef AMPH_CONSOLE_H
#define AMPH_CONSOLE_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdio.h>

#include "amph_model.h"
#include "amph_error.h"
#include "amph_spec.h"
#include "amph_units.h"
#include "amph_sim.h"
#include "view.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Opaque console: model, world, last run's trace, output streams.
typedef struct amph_console amph_console;

/// Returned by a command (or amph_console_source) that failed and has already
/// printed its message.
#define AMPH_CONSOLE_REPORTED (-2)

/// Deepest nesting of `source` (a script that sources itself stops here).
#define AMPH_CONSOLE_MAX_DEPTH 32

/// Most modules and most command rows one console holds.
#define AMPH_CONSOLE_MAX_MODULES 16
#define AMPH_CONSOLE_MAX_COMMANDS 128

/// Most steps one `run` may take: a billion steps is about 20 minutes of
/// wall time (memory does not grow with a run: it is measured as it goes),
/// 11.6 days of simulated time at sim.dt = 1 ms.
#define AMPH_CONSOLE_MAX_RUN_STEPS 1e9

/* ---------------------------------------------------------------- life */

/// Creates a console with the default model and view, no world, and its core
/// and sweep commands. out receives normal output, errout the error lines
/// (NULL: stdout, stderr). NULL when out of memory.
amph_console *amph_console_create(FILE *out, FILE *errout);
/// Frees the console and its world. NULL is accepted.
void amph_console_destroy(amph_console *c);

/* ---------------------------------------------------------------- running text */

/// Runs every command of text. where names the source in error lines: "-c",
/// "repl", "page" (live mode's web page) or a file name (then lines count from 1, "FILE:LINE: ..."; for
/// one-line "-c" and "repl" text the line is left out). Stops at the first
/// error (printed) and returns negative; stops early, returning 0, at `quit`.
int amph_console_exec(amph_console *c, const char *text, const char *where);

/// Runs a script file. A relative path is tried against the current directory,
/// then against the directory of the script now running (if any). A file that
/// cannot be read fails with "cannot open 'PATH': <reason>" in *err; an error
/// inside it is printed and returns AMPH_CONSOLE_REPORTED.
int amph_console_source(amph_console *c, const char *path, amph_err *err);

/// 1 after a `quit` command.
int amph_console_quit_requested(const amph_console *c);

/// Asks the text running on c, on whatever thread it runs, to stop: a run
/// stops at the next step boundary keeping its world, its samples and every
/// setting (its command fails with "interrupted at t = ..."), a sweep, a
/// study or a fit stops claiming points, and the text stops before its next
/// command. Returns 1 when a text was running (it stops), 0 when none was
/// (nothing to stop: the request is dropped). Each text given at the top
/// starts with no stop asked. Async-signal-safe (lock-free atomics only): the
/// REPL calls it from its SIGINT handler, live mode's Stop button from a
/// connection's thread.
int amph_console_request_stop(amph_console *c);
/// The text running on this thread only waits, from now (on 1) until it
/// stops waiting (0), for texts run on another thread (live wait): a stop
/// asked goes to those, not to it.
void amph_console_waiting(amph_console *c, int on);
/// Counts an interrupt from the person at the console that found no text
/// to stop (the REPL's Ctrl-C: amph_console_request_stop gave 0). Async-
/// signal-safe.
void amph_console_note_interrupt(amph_console *c);
/// How many amph_console_note_interrupt so far: a command that waits for the
/// person (live wait) ends when it changes.
unsigned amph_console_interrupts(const amph_console *c);
/// How a long command shows that it is working, on the error stream.
typedef enum amph_progress_mode {
    AMPH_PROGRESS_OFF = 0,   ///< nothing (the default)
    AMPH_PROGRESS_TTY = 1,   ///< one line rewritten in place, cleared at the end (a terminal)
    AMPH_PROGRESS_LINES = 2, ///< a line every `interval` seconds (a log)
} amph_progress_mode;

/// Seconds of estimated wall time above which a sweep asks before going on,
/// where the console can ask (amph_console_set_confirm: the REPL).
#define AMPH_SWEEP_ASK_S 60.0
/// A question to the person at the console: 1 for yes.
typedef int (*amph_confirm_fn)(void *ctx, const char *question);
/// Sets (fn NULL: clears) who answers questions; scripts and -c have no one.
void amph_console_set_confirm(amph_console *c, amph_confirm_fn fn, void *ctx);
/// 1 when someone can answer.
int amph_console_can_confirm(const amph_console *c);
/// Asks; 1 (yes) when no one can answer.
int amph_console_confirm(amph_console *c, const char *question);

/// Sets how `run`, `record` and `sweep` report progress: the simulated
/// time or points done, the rate, and the time left, at most every
/// interval seconds of wall time.
void amph_console_set_progress(amph_console *c, int mode, double interval);
/// The progress mode and its interval (s).
int amph_console_progress(const amph_console *c, double *interval);

/// 1 once a stop was asked for the text now running (amph_console_request_stop).
int amph_console_interrupted(const amph_console *c);
/// The stop flag itself, for a sweep's threads to read between points.
const atomic_int *amph_console_stop_flag(const amph_console *c);
/// Asks the console to stop running text (what `quit` does).
void amph_console_request_quit(amph_console *c);

/* ---------------------------------------------------------------- model and world */

/// The current spec (read-only; change it with amph_console_set_param).
const amph_spec *amph_console_spec(const amph_console *c);
/// The current view settings (read-only; change them with amph_console_set_param).
const amph_view *amph_console_view(const amph_console *c);
/// Puts back view settings saved from amph_console_view (values the table
/// accepted once): live mode keeps its live.* settings through a page's
/// `reset`.
void amph_console_restore_view(amph_console *c, const amph_view *saved);
/// Who answers questions now (NULL: no one), and its ctx into *ctx.
amph_confirm_fn amph_console_confirm_fn(const amph_console *c, void **ctx);

/// The model compiled from the current spec (compiled again when a
/// parameter changed since). NULL, with the reason, when the spec does not
/// compile (for example a robot that sinks).
const amph_model *amph_console_model(amph_console *c, amph_err *err);

/// Any parameter, physics or view, by exact name; NULL if none.
const amph_param *amph_console_param_find(const amph_console *c, const char *name);
/// Number of parameters (physics rows first, then view rows).
size_t amph_console_param_count(const amph_console *c);
/// Parameter i (0 <= i < count), or NULL.
const amph_param *amph_console_param_at(const amph_console *c, size_t i);
/// 1 when p is a physics parameter (a row of the spec's table).
int amph_console_param_is_physics(const amph_param *p);
/// The current value of p as a double.
double amph_console_param_get(const amph_console *c, const amph_param *p);

/// Sets one parameter (validated by the table). A physics row with
/// rebuild = 1 marks the world for rebuilding at its next use; any other
/// physics row is compiled and handed to the world between two steps; a
/// view row never touches the world.
int amph_console_set_param(amph_console *c, const amph_param *p, double value, amph_err *err);

/// Largest foot outline file (`.foot`) the console reads, bytes.
#define AMPH_CONSOLE_MAX_FOOT_FILE 32768
/// Sets a shape row (`foot.shape`, `foot.front.shape`, `foot.hind.shape`) to
/// the outline in a `.foot` file: a relative path is taken from the script
/// running (else from the current directory). Bad outlines are refused with
/// the file and line. 0 or negative.
int amph_console_set_foot_file(amph_console *c, const amph_param *p, const char *path, amph_err *err);
/// A shape row's value may be an outline written inline (amph_spec.h:
/// amph_outline_text_is_inline), "x y, x y, ..." in mm (the page's foot editor
/// sends these): `set foot.front.shape "0 -10, 6 -10, 6 10, 0 10"` sets one;
/// `get` and the record show it as written.
/// As amph_console_set_foot_file, into the spec `into` (a copy the caller
/// keeps) instead of the console's.
int amph_console_load_foot_file(amph_console *c, const amph_param *p, const char *path, amph_spec *into,
                                amph_err *err);
/// Formats row p's value: a foot read from a file as its file, otherwise as
/// the table does (exact: digits enough to read it back). 0, or negative
/// when buf is too small.
int amph_console_param_text(const amph_console *c, const amph_param *p, int exact, char *buf, size_t n);

/// Resets one parameter (p) to its default, marking the world for
/// rebuilding only if that row rebuilds it, or, with p NULL, every parameter
/// and the world.
void amph_console_reset(amph_console *c, const amph_param *p);

/// The world, created from the compiled model on first use and rebuilt when
/// marked (printing "world rebuilt (NAME changed): t = 0"). NULL on error.
amph_sim *amph_console_world(amph_console *c, amph_err *err);

/// The world as it is, or NULL before the first is built; never builds one.
const amph_sim *amph_console_sim(const amph_console *c);

/// Steps the world for `seconds` (s, > 0, within the run limit), keeping the
/// samples of this run only, calling every module's hooks (run_begin, step
/// after each step, run_end). A failed run marks the world for rebuilding.
int amph_console_run(amph_console *c, double seconds, amph_err *err);

/// How to make the world and the view as they are now, then run `then`
/// (console text; the provenance grammar, escapes included, is csv.h's):
/// "amphibox VERSION; reproduce: amphibox -c \"set ...; run T; ...; set
/// render.width 640; THEN\"": the physics parameters that differ from
/// their defaults when the world was built, each later change before the run
/// it came before, every run with its exact length, and the view settings
/// that differ. Into buf; 0, or negative when it does not fit.
int amph_console_provenance(amph_console *c, const char *then, char *buf, size_t cap);
/// Where the record stands now, for amph_console_provenance_at: an opaque
/// mark ((size_t)-1 when the record is too long to keep), after the world
/// (built here if there is none yet) and the sets made so far. A mark taken
/// before the world was built again no longer points into the record, which
/// began again there; amph_console_provenance_at then says so instead of a
/// reproduce line.
size_t amph_console_recipe_mark(amph_console *c);
/// Writes the command argv[0..argc) into buf as console text, for `then`
/// and `insert` of amph_console_provenance (the same as
/// amph_console_words_text). 0, or negative when buf is too small.
int amph_console_command_text(int argc, char *const *argv, char *buf, size_t cap);
/// Appends console text ("caption \"TEXT\"; ") to the record now, after the
/// sets made before it: a module's command whose state a record must hold.
/// Without a world yet it does nothing (the record then begins with the
/// modules' record_state).
void amph_console_record_text(amph_console *c, const char *text);
/// The record itself, as console text: "set ...; run T; ...; set ...; " (the
/// sets and exact runs that make the world and the view as they are now,
/// from a fresh console). 0, or negative when it is too long to have been
/// kept or does not fit in buf.
int amph_console_recipe_text(amph_console *c, char *buf, size_t cap);
/// Writes the command argv[0..argc) into buf as console text that reads
/// back to the same words (double quotes, \" and \\ where needed). 0, or
/// negative when buf is too small or a word holds a line break.
int amph_console_words_text(int argc, char *const *argv, char *buf, size_t cap);
/// The same with `insert` put in at an earlier mark (a clip's `record start
/// FILE; ` where it began).
int amph_console_provenance_at(amph_console *c, size_t mark, const char *insert, const char *then, char *buf,
                               size_t cap);

/// A run in pieces, for a world stepped as time goes by (live mode):
/// amph_console_run_open begins a run as `run` does (builds the world if
/// needed, starts its metrics, calls each module's run_begin; planned is
/// the length in s that progress reports count against, 0 when unknown),
/// amph_console_run_steps takes n more steps of it, and
/// amph_console_run_close ends it (run_end hooks, the run's exact length
/// into the record; a failed rc marks the world for rebuilding) and returns
/// 0 when rc was 0, else -1. amph_console_run is the three in one.
int amph_console_run_open(amph_console *c, double planned, amph_err *err);
int amph_console_run_steps(amph_console *c, long n, amph_err *err);
int amph_console_run_close(amph_console *c, int rc);
/// 1 between amph_console_run_open and amph_console_run_close.
int amph_console_run_is_open(const amph_console *c);

/// The meter of the last run (amph_metrics.h): its sample count, first and
/// last samples (empty before the first run).
const amph_meter *amph_console_meter(const amph_console *c);

/// The metrics of the last run, from its start plus metrics.settle (the
/// value it started with: a changed metrics.settle is refused, run again).
int amph_console_metrics(amph_console *c, amph_metrics *out, amph_err *err);

/* ---------------------------------------------------------------- streams and limits */

/// Normal output stream.
FILE *amph_console_out(const amph_console *c);
/// Where a command's data goes when it is given no file, or "-" (a sweep's
/// CSV, a trace to "-"): the output stream unless set apart.
FILE *amph_console_data_out(const amph_console *c);
/// Sets where data given no file goes (NULL: the output stream again), so
/// that notes and data can be told apart (--rerun: data to standard output,
/// notes to standard error).
void amph_console_set_data_out(amph_console *c, FILE *data);
/// Error stream.
FILE *amph_console_errout(const amph_console *c);

/// Limits the simulated time one command may ask for, s: a `run`'s SECONDS,
/// or a sweep's points times (settle + measure). Default: no limit (INFINITY).
void amph_console_set_max_sim_seconds(amph_console *c, double seconds);
/// The limit set by amph_console_set_max_sim_seconds, s.
double amph_console_max_sim_seconds(const amph_console *c);
/// 0 when a command may simulate `seconds` in all, else -1 with "WHAT are
/// S s of simulation, more than LIMIT of L s" (what: "41 points of 30 s").
/// Every command that simulates a known total asks before it starts.
int amph_console_check_sim(const amph_console *c, double seconds, const char *what, amph_err *err);
/// Names where the limit comes from in its messages ("live.max_run, the
/// page's limit"; NULL: "this console's limit"). The text must outlive it.
void amph_console_set_max_sim_why(amph_console *c, const char *why);
/// That name.
const char *amph_console_max_sim_why(const amph_console *c);

/// Sets the output streams (NULL: stdout, stderr), e.g. to capture what one
/// command prints.
void amph_console_set_streams(amph_console *c, FILE *out, FILE *errout);

/// Where a command may write the file it was given: "-" and, with no output
/// root, any path pass as they are; under a root (amph_console_set_file_root)
/// a relative path without ".." is put under it (the root folder is made
/// when missing) and any other is refused. Refused too while writes are off.
/// Every command that writes a file asks this first. 0 or negative.
int amph_console_output_path(amph_console *c, const char *path, char *buf, size_t cap, amph_err *err);
/// From now on every output a command asks amph_console_output_path for
/// goes to target ("-": standard output), and a second, differently named
/// output is refused: a record replayed writes the one file it made.
/// NULL or "" turns it off.
void amph_console_redirect_outputs(amph_console *c, const char *target);
/// 1 while outputs are redirected (amph_console_redirect_outputs), else 0.
int amph_console_redirecting(const amph_console *c);
/// Keeps outputs under dir (NULL or "": anywhere): their names are checked
/// by amph_console_output_path, and the files are opened beneath dir on the
/// calling thread (amph_file_sink_confine), no link followed.
void amph_console_set_file_root(amph_console *c, const char *dir);

/// Allows (1, the default) or forbids (0) commands that write files, such as
/// `sweep ... out FILE`; a fuzzing harness forbids them.
void amph_console_allow_writes(amph_console *c, int allowed);
/// 1 when commands may write files. A command that writes checks this first.
int amph_console_writes_allowed(const amph_console *c);

/* ---------------------------------------------------------------- commands */

/// What a command's first argument names, for the REPL's completion.
typedef enum amph_arg_kind {
    AMPH_ARG_NONE = 0,  ///< free text or a number
    AMPH_ARG_PARAM = 1, ///< a parameter name (or a prefix of one)
    AMPH_ARG_NAME = 2,  ///< a command or a parameter name
    AMPH_ARG_FILE = 3,  ///< a file name
} amph_arg_kind;

/// A command's function: argv[0] is the command's name, argv[1..argc-1] its
/// arguments (already counted against min_args and max_args). It writes its
/// error (without the command's name) into *err and returns negative.
typedef int (*amph_command_fn)(amph_console *c, int argc, char **argv, amph_err *err);

/// What a command does, as flags on its row (as Redis's command table has
/// "write" and "denyoom"): the live page's policy, `help`, the manual page
/// and the reference page are made from them. Every row names exactly one
/// of AMPH_CMD_PAGE and AMPH_CMD_CONSOLE (amph_console_add_commands refuses
/// a row with neither or both).
enum {
    AMPH_CMD_PAGE = 1 << 0,    ///< may run from the live page
    AMPH_CMD_CONSOLE = 1 << 1, ///< at the console only (scripts, -c, the REPL), never from the page
    AMPH_CMD_READS = 1 << 2,   ///< reads files named in its arguments (the page: only with live.allow_files 1)
    AMPH_CMD_WRITES = 1 << 3,  ///< writes files (refused where writing is turned off)
    AMPH_CMD_LONG = 1 << 4,    ///< may run for long: it steps worlds, and Ctrl-C stops it
    AMPH_CMD_ASKS = 1 << 5,    ///< may ask to go on (at the prompt); from the page it is refused instead
};

/// The flags as words, for help and the docs: "page, writes files, long"
/// into buf (n bytes). Returns buf.
char *amph_command_flags_text(unsigned flags, char *buf, size_t n);

/// One row of the command table.
typedef struct amph_command {
    const char *name;    ///< e.g. "sweep"
    const char *usage;   ///< arguments, e.g. "NAME FROM TO STEP [settle S] ..."
    const char *doc;     ///< one line
    int min_args;        ///< fewest arguments
    int max_args;        ///< most arguments, -1: no limit
    amph_arg_kind arg;   ///< what the first argument names
    amph_command_fn fn;
    unsigned flags;      ///< AMPH_CMD_*: where it may run and what it does
} amph_command;

/// Registers n command rows (kept by pointer: rows must outlive the console).
/// Fails when a name is taken or the registry is full.
int amph_console_add_commands(amph_console *c, const amph_command *rows, size_t n, amph_err *err);
/// Number of registered commands.
size_t amph_console_command_count(const amph_console *c);
/// Command i in the order registered (0 <= i < count), or NULL.
const amph_command *amph_console_command_at(const amph_console *c, size_t i);
/// Command by exact name, or NULL.
const amph_command *amph_console_command_find(const amph_console *c, const char *name);

/// Which names amph_console_suggest considers (flags, or-ed).
enum { AMPH_SUGGEST_COMMANDS = 1, AMPH_SUGGEST_PARAMS = 2 };

/// The command and/or parameter name nearest to word (edit distance, or a name
/// that word begins), or NULL when none is near enough to suggest.
const char *amph_console_suggest(const amph_console *c, const char *word, int which);

/* ---------------------------------------------------------------- modules */

/// A module's hooks; any may be NULL. ctx is the module's own state.
typedef struct amph_console_module {
    const char *name; ///< e.g. "film"
    void *ctx;
    /// Before a run's first step (a failure stops the run before it starts).
    int (*run_begin)(void *ctx, amph_console *c, const amph_sim *s, amph_err *err);
    /// After every step of a run (an amph_step_fn): a failure stops the run.
    int (*step)(void *ctx, const amph_sim *s, amph_err *err);
    /// After a run, failed or not.
    void (*run_end)(void *ctx, amph_console *c, const amph_sim *s);
    /// The world was built anew: forget what was kept of the old one.
    void (*world_changed)(void *ctx);
    /// The console text that sets again what this module holds and a record
    /// must hold (the caption: "caption \"TEXT\"; "), into buf, where a
    /// record begins (a world built); 0, or negative for nothing to write.
    int (*record_state)(void *ctx, char *buf, size_t cap);
    /// At the end of the program, successful or not (amph_console_finish).
    int (*finish)(void *ctx, amph_console *c, amph_err *err);
    /// When the console is destroyed.
    void (*destroy)(void *ctx);
} amph_console_module;

/// Registers a module (copied); its destroy hook runs with the console's.
int amph_console_add_module(amph_console *c, const amph_console_module *m, amph_err *err);
/// The ctx of the module registered under name, or NULL.
void *amph_console_module_ctx(const amph_console *c, const char *name);

/* ---------------------------------------------------------------- live mode */

/// Runs text handed over by a forwarder (below) as commands given at the top,
/// while the thread that gave them waits inside its own text.
int amph_console_exec_forwarded(amph_console *c, const char *text, const char *where);

/// Offered every text at amph_console_exec's entry, before the console is
/// touched: returns 1 when it took the text (run on another thread, its
/// result in *rc, negative when that failed and was reported), 0 to run it
/// here. Live mode hands a text given on any thread but the world's to the
/// world's thread whole, with the caller's context: forwarding is decided
/// by the caller's thread, never by what the console is doing.
typedef int (*amph_forward_fn)(void *ctx, const char *text, const char *where, int *rc);
/// Sets (fn NULL: clears) the forwarder.
void amph_console_set_forward(amph_console *c, amph_forward_fn fn, void *ctx);
/// Called on the thread that ran a top-level text once it is done (the
/// console's script stack empty again): live mode's world thread starts
/// taking commands only then.
typedef void (*amph_idle_fn)(void *ctx);
/// Sets (fn NULL: clears) the idle hook.
void amph_console_set_idle(amph_console *c, amph_idle_fn fn, void *ctx);
/// Asked before every command runs, sourced ones too: negative (with *err)
/// refuses it.
typedef int (*amph_command_guard_fn)(void *ctx, int argc, char **argv, amph_err *err);
/// Told after each command given at the top of a text ran, with its result.
typedef void (*amph_command_done_fn)(void *ctx, int argc, char **argv, int rc);
/// Sets (NULL: clears) the guard and the observer of commands.
void amph_console_set_command_hooks(amph_console *c, amph_command_guard_fn guard, amph_command_done_fn done,
                                    void *ctx);


/// At the end of the program, successful or not: runs every module's finish
/// hook (the film finalises a clip left recording, keeps it and says so).
/// 0 or negative.
int amph_console_finish(amph_console *c, amph_err *err);

/// Registers the core commands (set, get, list, ..., help, quit); done by
/// amph_console_create.
int amph_console_core_register(amph_console *c, amph_err *err);
/// Registers `sweep` (sweep_cmd.c); done by amph_console_create.
int amph_sweep_register(amph_console *c, amph_err *err);

#ifdef __cplusplus
}
#endif

#endif
