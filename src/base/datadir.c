/* src/base/datadir.c: the data dir and the lookup of default inputs (datadir.h).
 *
 * GR_DATADIR is set by the Makefile for this file alone: the source tree for the build
 * there, $(PREFIX)/share/gearrig for the copy `make install` builds.
 */
#include "gearrig/datadir.h"

#include "gearrig/error.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#ifndef GR_DATADIR
#define GR_DATADIR "/usr/local/share/gearrig"
#endif

#define DATADIR_MAX 4096

const char *
gr_datadir(void)
{
    static _Thread_local char buf[DATADIR_MAX];
    const char *env = getenv("GEARRIG_DATADIR");
    const char *dir = env && *env ? env : GR_DATADIR;
    size_t len = strlen(dir);
    while (len > 1 && dir[len - 1] == '/') /* "/opt/gr/" is "/opt/gr", "/" stays */
        len--;
    if (len >= sizeof buf)
        len = sizeof buf - 1; /* a path that long names nothing that opens */
    memcpy(buf, dir, len);
    buf[len] = '\0';
    return buf;
}

int
gr_datadir_find(const char *rel, char *out, size_t n, bool *in_datadir)
{
    struct stat st;
    bool here = rel[0] == '/' || stat(rel, &st) == 0;
    int len = here ? snprintf(out, n, "%s", rel) : snprintf(out, n, "%s/%s", gr_datadir(), rel);
    if (in_datadir)
        *in_datadir = !here;
    return len >= 0 && (size_t)len < n
               ? GR_OK
               : gr_error(GR_EINVAL, "the default file's path is too long: '%s'", rel);
}

int
gr_datadir_rebase(const char *path, char *out, size_t n)
{
    const char *dd = gr_datadir();
    size_t dlen = strlen(dd);
    int len = -1;
    if (dlen > 1 && strncmp(path, dd, dlen) == 0 && path[dlen] == '/') {
        /* The components below the data dir, "." dropped and ".." taking one back; a path
         * that climbs out of the data dir is left alone. */
        const char *p = path + dlen;
        size_t used = 0;
        bool escaped = false;
        while (*p && !escaped && used < n) {
            while (*p == '/')
                p++;
            size_t c = strcspn(p, "/");
            if (c == 0 || (c == 1 && p[0] == '.')) {
                /* nothing */
            } else if (c == 2 && p[0] == '.' && p[1] == '.') {
                if (used == 0)
                    escaped = true;
                while (used > 0 && out[--used] != '/')
                    ;
            } else if (used + (used > 0) + c < n) {
                if (used > 0)
                    out[used++] = '/';
                memcpy(out + used, p, c);
                used += c;
            } else {
                used = n; /* too long */
            }
            p += c;
        }
        if (!escaped && used > 0 && used < n) {
            out[used] = '\0';
            return GR_OK;
        }
        if (!escaped && used >= n)
            return gr_error(GR_EINVAL, "path too long: '%s'", path);
    }
    len = snprintf(out, n, "%s", path);
    return len >= 0 && (size_t)len < n ? GR_OK : gr_error(GR_EINVAL, "path too long: '%s'", path);
}
