/* tests/tmpfs.h: a small tmpfs of the test's own, to make a disk really fill up and free again
 * (header-only, test code only).
 *
 * tt_tmpfs_mount() moves the test process into a mount namespace of its own (unshare
 * CLONE_NEWNS, with / made private so that nothing leaks to the rest of the machine), then
 * mounts a tmpfs of the given size on a fresh folder. Programs the test starts inherit the
 * namespace and see the same small disk; when the test process exits the namespace and the
 * tmpfs go with it, even after a crash. unshare refuses a process that has started threads
 * (an in-process sweep starts OpenMP's): the tmpfs is then mounted where the test runs and
 * tt_tmpfs_unmount takes it away (a crash in between leaves it mounted). It needs
 * CAP_SYS_ADMIN (root): without it the function returns NULL and the test calls skip(), which
 * cmocka counts as skipped ("[  SKIPPED ]") and mk/run-tests.sh adds to its closing line. The
 * namespace is entered once per process; later calls only mount another tmpfs.
 *
 * tt_fill() fills what is left of the disk with one file, so that the next write fails with
 * ENOSPC; removing that file frees the disk again.
 */
#ifndef GEARRIG_TMPFS_H
#define GEARRIG_TMPFS_H

#include <errno.h>
#include <fcntl.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mount.h>
#include <unistd.h>

#ifndef CLONE_NEWNS
#define CLONE_NEWNS 0x00020000
#endif
int unshare(int flags); /* <sched.h> declares it only under _GNU_SOURCE */

/* A tmpfs of size_kib KiB on a new folder (caller frees the name), or NULL when this process
 * may not mount. */
static inline char *
tt_tmpfs_mount(long size_kib)
{
    static int in_namespace;
    if (!in_namespace && unshare(CLONE_NEWNS) == 0
        && mount("none", "/", NULL, MS_REC | MS_PRIVATE, NULL) == 0)
        in_namespace = 1;
    char *d = strdup("/tmp/gearrig-tmpfs.XXXXXX");
    if (!d || !mkdtemp(d)) {
        free(d);
        return NULL;
    }
    char opts[64];
    snprintf(opts, sizeof opts, "size=%ldk,mode=0755", size_kib);
    if (mount("tmpfs", d, "tmpfs", 0, opts) != 0) {
        rmdir(d);
        free(d);
        return NULL;
    }
    return d;
}

/* Unmount and remove the folder; frees d. */
static inline void
tt_tmpfs_unmount(char *d)
{
    umount2(d, MNT_DETACH);
    rmdir(d);
    free(d);
}

/* Write zeros to path until the disk is full; the bytes written. */
static inline long
tt_fill(const char *path)
{
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0)
        return -1;
    static const char zeros[4096];
    long total = 0;
    for (;;) {
        ssize_t w = write(fd, zeros, sizeof zeros);
        if (w <= 0)
            break;
        total += w;
    }
    /* the last partial page too, so that not even a byte fits */
    for (;;) {
        ssize_t w = write(fd, zeros, 1);
        if (w <= 0)
            break;
        total += w;
    }
    close(fd);
    return total;
}

#endif
