/* include/gearrig/datadir.h: where gearrig finds its default inputs (configs, rigdata).
 *
 * The data dir holds configs/, rigdata/ and examples/ as the source tree does. It is
 * GEARRIG_DATADIR when that is set and not empty, else the folder compiled in: the source
 * tree for the program built there, $(PREFIX)/share/gearrig for the one `make install`
 * puts in $(PREFIX)/bin. A default input (`gearrig report` without SESSION reads
 * configs/cl100.ini) is looked up in the current folder first, so that the source tree
 * keeps working as it always has, and then in the data dir. The data dir holds no
 * reports: they are written below the current folder (gr_datadir_rebase()).
 */
#ifndef GEARRIG_DATADIR_H
#define GEARRIG_DATADIR_H

#include <stdbool.h>
#include <stddef.h>

/* The data dir, without a trailing '/': GEARRIG_DATADIR or the compiled-in folder. */
const char *gr_datadir(void);

/* The default input rel (a relative path such as "configs/cl100.ini"): rel itself when it
 * exists from the current folder, else gr_datadir()/rel, into out (n bytes); *in_datadir
 * (may be NULL) says which. Whether the data dir's file exists is left to the read that
 * follows, which names it. GR_EINVAL when it does not fit. */
int gr_datadir_find(const char *rel, char *out, size_t n, bool *in_datadir);

/* path, when it names a file in the data dir (gr_datadir()/..., "." and ".." components
 * taken as written), as the same file below the current folder instead: the claims file
 * of the data dir names ../reports/cl100/summary.json, which is read as
 * reports/cl100/summary.json here. Any other path is copied as it is. GR_EINVAL when it
 * does not fit in out (n bytes). */
int gr_datadir_rebase(const char *path, char *out, size_t n);

#endif
