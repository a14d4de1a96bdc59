/* include/gearrig/cleanup.h: the program's one handler of fatal signals.
 *
 * A program killed while it writes would leave its temporary files (outfile.h) and its
 * temporary report folder (replace.h) behind. gr_cleanup_install() sets one handler for
 * SIGINT, SIGTERM, SIGHUP, SIGPIPE and SIGXFSZ (a file past RLIMIT_FSIZE), leaving alone a
 * signal that is ignored (nohup, `trap '' INT`, a parent's SIG_IGN: an ignored signal stays
 * ignored). The handler removes the temporary files of the outputs being written and the
 * temporary folder being built, if any, then dies of the signal as it would have without a
 * handler (the shell sees 128 + the signal), on every command alike.
 *
 * While a folder is being moved into place (gr_cleanup_folder_claim .. _done) a signal is
 * held, not acted on: removing the folder then could leave no report at the destination.
 * gr_cleanup_folder_done() acts on a held signal at once, so the program dies of it with
 * the move complete.
 *
 * The handler may run on any thread (OpenMP workers do not block signals): the folder's
 * state is an atomic that the handler and the mover each claim by compare-and-swap, and the
 * handler uses only async-signal-safe calls (openat, getdents64, unlinkat, close, unlink,
 * sigaction, sigprocmask, raise; no malloc, no stdio).
 */
#ifndef GEARRIG_CLEANUP_H
#define GEARRIG_CLEANUP_H

/* Install the handler for the five signals (each one not ignored). */
void gr_cleanup_install(void);

/* dir (a folder being built, to be removed whole on a signal) is armed; GR_EINVAL when the
 * name does not fit the handler's static buffer (4096 bytes) or another folder is armed. */
int gr_cleanup_folder_arm(const char *dir);

/* The folder is complete or abandoned: from here the caller moves or removes it, and a
 * signal is held. Waits (for ever) when a handler is removing the folder already: that
 * handler ends the program. */
void gr_cleanup_folder_claim(void);

/* The move or removal is over: no folder is armed. A signal held meanwhile is acted on
 * now (the program dies of it). */
void gr_cleanup_folder_done(void);

#endif
