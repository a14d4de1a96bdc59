/* src/base/replace.c: a report folder replaced whole, or not at all (replace.h).
 *
 * The checks run twice, before the work (so that a refused destination costs nothing) and
 * just before the move (the folder may have changed in the minutes the work took). The
 * move is two renames, the previous folder set aside as <dest>.old.PID first; the signal
 * handler of cleanup.h holds a signal in between.
 */
#define _XOPEN_SOURCE 700 /* mkdtemp, nftw, realpath */

#include "gearrig/replace.h"

#include "gearrig/cleanup.h"
#include "gearrig/error.h"
#include "gearrig/json.h"
#include "gearrig/path.h"

#include <dirent.h>
#include <errno.h>
#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int
remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st;
    (void)flag;
    (void)ftw;
    return remove(path);
}

void
gr_replace_remove_tree(const char *dir)
{
    nftw(dir, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* True when path, or the place of its last component (a symlink is removed with the folder
 * that holds it, whatever it points to), lies in or is the folder root (canonical). */
static bool
path_under(const char *root, const char *path)
{
    if (strcmp(root, "/") == 0)
        return true;
    size_t n = strlen(root);
    char *where[2] = {realpath(path, NULL), gr_path_resolve_new(path)};
    bool in = false;
    for (int i = 0; i < 2; i++) {
        in = in || (where[i] && strncmp(where[i], root, n) == 0
                    && (where[i][n] == '/' || where[i][n] == '\0'));
        free(where[i]);
    }
    return in;
}

/* dir holds nothing but "." and "..". */
static bool
is_empty_folder(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return false;
    bool empty = true;
    for (struct dirent *e; empty && (e = readdir(d));)
        empty = strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0;
    closedir(d);
    return empty;
}

bool
gr_replace_is_report(const char *dir)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *buf;
    if (gr_file_read(path, "a summary", &buf, NULL) != GR_OK)
        return false;
    gr_json *doc = gr_json_parse(buf);
    const char *by = gr_json_string(gr_json_get(doc, "generated_by"));
    bool yes = by && strncmp(by, "gearrig ", 8) == 0;
    gr_json_free(doc);
    free(buf);
    return yes;
}

int
gr_replace_check(const char *dest, const char *const *inputs, size_t n)
{
    const char *base = strrchr(dest, '/');
    base = base ? base + 1 : dest;
    if (!*base || strcmp(base, ".") == 0 || strcmp(base, "..") == 0)
        return gr_error(GR_EINVAL, "the report folder needs a name of its own, not '.', '..' "
                        "or '/': '%s'", dest);
    struct stat st;
    if (lstat(dest, &st) != 0) /* absent (or under a file: mkdtemp says so) */
        return errno == ENOENT || errno == ENOTDIR
                   ? GR_OK
                   : gr_error(GR_EIO, "cannot inspect the report folder (%s): '%s'",
                              strerror(errno), dest);
    if (S_ISLNK(st.st_mode))
        return gr_error(GR_EINVAL, "refusing to replace a symbolic link with a report: '%s'",
                        dest);
    if (!S_ISDIR(st.st_mode))
        return gr_error(GR_EINVAL, "refusing to replace a file with a report: '%s'", dest);
    char *root = realpath(dest, NULL);
    if (!root)
        return gr_error(GR_EIO, "cannot inspect the report folder (%s): '%s'", strerror(errno),
                        dest);
    const char *in = NULL;
    for (size_t i = 0; i < n && !in; i++)
        if (inputs[i] && inputs[i][0] && path_under(root, inputs[i]))
            in = inputs[i];
    free(root);
    if (in)
        return gr_error(GR_EINVAL, "refusing to replace a folder that holds an input of the "
                        "session (%s): '%s'", in, dest);
    if (!gr_replace_is_report(dest) && !is_empty_folder(dest)) /* nothing to lose */
        return gr_error(GR_EINVAL, "refusing to replace a folder that is not a gearrig report "
                        "(no summary.json written by gearrig): '%s'", dest);
    return GR_OK;
}

int
gr_replace_begin(const char *dest, char *tmp, size_t n)
{
    int len = snprintf(tmp, n, "%s.tmp.XXXXXX", dest);
    if (len < 0 || (size_t)len >= n)
        return gr_error(GR_EINVAL, "the report folder's name is too long: '%s'", dest);
    if (!mkdtemp(tmp)) /* named as the user gave it: the random name says nothing */
        return gr_error(GR_EIO, "cannot create the report folder (%s): '%s'", strerror(errno),
                        dest);
    int rc = gr_cleanup_folder_arm(tmp);
    if (rc != GR_OK)
        gr_replace_remove_tree(tmp);
    return rc;
}

/* The two renames; the previous folder is put back when the second fails. */
static int
move_into_place(const char *tmp, const char *dest)
{
    char old[4200];
    snprintf(old, sizeof old, "%s.old.%ld", dest, (long)getpid());
    struct stat st;
    bool had = lstat(dest, &st) == 0;
    if (had && rename(dest, old) != 0)
        return gr_error(GR_EIO, "cannot move the previous report aside (%s): '%s'",
                        strerror(errno), dest);
    if (rename(tmp, dest) != 0) {
        int rc = gr_error(GR_EIO, "cannot rename the report into place (%s): '%s'",
                          strerror(errno), dest);
        if (had)
            rename(old, dest);
        return rc;
    }
    if (had)
        gr_replace_remove_tree(old);
    return GR_OK;
}

int
gr_replace_commit(const char *tmp, const char *dest)
{
    mode_t mask = umask(0); /* mkdtemp made it 0700: the mode a mkdir would give instead */
    umask(mask);
    gr_cleanup_folder_claim();
    int rc = GR_OK;
    if (chmod(tmp, 0777 & ~mask) != 0)
        rc = gr_error(GR_EIO, "cannot set the report folder's mode (%s): '%s'", strerror(errno),
                      dest);
    if (rc == GR_OK)
        rc = move_into_place(tmp, dest);
    if (rc != GR_OK)
        gr_replace_remove_tree(tmp);
    gr_cleanup_folder_done();
    return rc;
}

void
gr_replace_abort(const char *tmp)
{
    gr_cleanup_folder_claim();
    gr_replace_remove_tree(tmp);
    gr_cleanup_folder_done();
}
