/* src/base/cleanup.c: the program's one handler of fatal signals (cleanup.h).
 *
 * The temporary files are outfile.c's (gr_outfile_remove_pending); the temporary folder is
 * named here, in static storage, with its state in an atomic: IDLE (none), BUILDING (the
 * handler may remove it), MOVING (its owner moves or removes it: a signal is held),
 * CLEANING (a handler is removing it; that handler ends the program). The folder is
 * removed with getdents64 and unlinkat, because readdir and nftw may allocate; a report
 * nests 2 deep and 8 levels are followed.
 */
#define _DEFAULT_SOURCE /* syscall(): getdents64 */

#include "gearrig/cleanup.h"

#include "gearrig/error.h"
#include "gearrig/outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdint.h>
#include <string.h>
#include <sys/syscall.h>
#include <unistd.h>

enum { FOLDER_IDLE, FOLDER_BUILDING, FOLDER_MOVING, FOLDER_CLEANING };
static atomic_int folder_phase;
static volatile sig_atomic_t held_signal;
static char folder[4096];

/* What getdents64 returns (linux/dirent.h). */
struct raw_dirent {
    uint64_t ino;
    int64_t off;
    unsigned short reclen;
    unsigned char type;
    char name[];
};

/* Remove name (under the folder fd parent) and all in it with async-signal-safe calls
 * only. 0 when removed. */
static int
remove_tree_raw(int parent, const char *name, int depth)
{
    int fd = openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW);
    if (fd < 0)
        return -1;
    char buf[4096];
    long n;
    /* Reading from the start after each batch: entries removed meanwhile are not skipped. */
    while (lseek(fd, 0, SEEK_SET) == 0 && (n = syscall(SYS_getdents64, fd, buf, sizeof buf)) > 0) {
        int removed = 0;
        for (long off = 0; off < n;) {
            const struct raw_dirent *d = (const struct raw_dirent *)(const void *)(buf + off);
            off += d->reclen;
            const char *e = d->name;
            if (e[0] == '.' && (e[1] == '\0' || (e[1] == '.' && e[2] == '\0')))
                continue;
            if (unlinkat(fd, e, 0) == 0 || (depth < 8 && remove_tree_raw(fd, e, depth + 1) == 0))
                removed++;
        }
        if (!removed)
            break; /* only "." and "..", or what cannot be removed */
    }
    close(fd);
    return unlinkat(parent, name, AT_REMOVEDIR);
}

/* Die of sig as without a handler: the default action back, the signal unblocked (it is
 * blocked while its handler runs), raised again. */
static void
die_of(int sig)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = SIG_DFL;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, NULL);
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, sig);
    sigprocmask(SIG_UNBLOCK, &set, NULL);
    raise(sig);
    _exit(128 + sig); /* not reached: the default action of these five ends the program */
}

static void
on_fatal_signal(int sig)
{
    int saved = errno;
    int expect = FOLDER_BUILDING;
    if (atomic_compare_exchange_strong(&folder_phase, &expect, FOLDER_CLEANING)) {
        remove_tree_raw(AT_FDCWD, folder, 0);
    } else if (expect != FOLDER_IDLE) {
        held_signal = sig; /* moving: gr_cleanup_folder_done acts on it; cleaning: that ends */
        errno = saved;
        return;
    }
    gr_outfile_remove_pending();
    die_of(sig);
}

void
gr_cleanup_install(void)
{
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGXFSZ};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
        struct sigaction old;
        if (sigaction(sigs[i], NULL, &old) != 0 || old.sa_handler == SIG_IGN)
            continue;
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_fatal_signal;
        sigemptyset(&sa.sa_mask);
        for (size_t k = 0; k < sizeof sigs / sizeof sigs[0]; k++)
            sigaddset(&sa.sa_mask, sigs[k]); /* one handler at a time on this thread */
        sigaction(sigs[i], &sa, NULL);
    }
}

int
gr_cleanup_folder_arm(const char *dir)
{
    size_t n = strlen(dir);
    if (n >= sizeof folder)
        return gr_error(GR_EINVAL, "folder name too long to clean up on a signal: '%s'", dir);
    if (atomic_load(&folder_phase) != FOLDER_IDLE)
        return gr_error(GR_EINVAL, "another temporary folder is being built: '%s'", folder);
    memcpy(folder, dir, n + 1);
    atomic_store(&folder_phase, FOLDER_BUILDING);
    return GR_OK;
}

void
gr_cleanup_folder_claim(void)
{
    int expect = FOLDER_BUILDING;
    if (!atomic_compare_exchange_strong(&folder_phase, &expect, FOLDER_MOVING)
        && expect == FOLDER_CLEANING)
        for (;;)
            pause(); /* a handler is removing the folder and will end the program */
}

void
gr_cleanup_folder_done(void)
{
    atomic_store(&folder_phase, FOLDER_IDLE);
    int sig = held_signal;
    if (sig) {
        gr_outfile_remove_pending();
        die_of(sig);
    }
}
