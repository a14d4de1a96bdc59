/* include/gearrig/replace.h: a report folder replaced whole, or not at all.
 *
 * outfile.h does this for one file; this is the same for a folder of them. The new folder
 * is built under a temporary name beside the destination (<dest>.tmp.XXXXXX, so that the
 * renames stay on one file system), and moved into place only when complete: an
 * interrupted or failed run leaves the previous folder as it was. While it is being built,
 * the program's signal handler (cleanup.h) removes it on a fatal signal; while it is being
 * moved, a signal waits for the move to end.
 *
 * Because the move removes the previous folder whole, a destination may be replaced only
 * when it is absent, empty, or a previous report (its summary.json a JSON object whose
 * generated_by reads "gearrig <version>", as every report writes it), and when it holds
 * none of the run's inputs (under any spelling, or through a symbolic link inside it).
 *
 * The move is atomic where the kernel has renameat2(RENAME_EXCHANGE) (Linux 3.15, on the
 * usual local file systems): the new folder and the previous one swap names in one step,
 * so the destination always holds a whole report. Elsewhere two renames do it (the
 * previous folder set aside as <dest>.old.PID first), and a SIGKILL between them leaves
 * the destination empty with the previous report at <dest>.old.PID. The temporary names
 * carry the process id (<dest>.tmp.PID.XXXXXX), and gr_replace_begin removes the ones
 * beside its destination whose process is gone.
 */
#ifndef GEARRIG_REPLACE_H
#define GEARRIG_REPLACE_H

#include <stdbool.h>
#include <stddef.h>

/* Whether dir holds a summary.json written by gearrig (see above). */
bool gr_replace_is_report(const char *dir);

/* GR_OK when dest may be replaced: it needs a name of its own (not ".", ".." or "/"), and
 * is absent, or a folder (not a symbolic link) that is empty or a previous report and in
 * which none of the n inputs lies (GR_EINVAL naming the first). */
int gr_replace_check(const char *dest, const char *const *inputs, size_t n);

/* Make the temporary folder <dest>.tmp.PID.XXXXXX (its name into tmp, n bytes) and arm
 * the signal handler with it, after removing the temporary and set-aside folders of dest
 * whose process no longer exists. GR_EIO naming dest (not the random name) when it cannot
 * be made. */
int gr_replace_begin(const char *dest, char *tmp, size_t n);

/* Move the finished folder tmp to dest: its mode set to what mkdir would give (0777 less
 * the umask), the previous dest set aside, tmp renamed in, the previous one removed. On a
 * failure the previous dest is put back and tmp removed. A signal arriving meanwhile ends
 * the program only once the move is over. */
int gr_replace_commit(const char *tmp, const char *dest);

/* Give up: remove tmp whole (signals held meanwhile). */
void gr_replace_abort(const char *tmp);

/* For tests: hook(step) is called after each step of a move (a test kills itself there,
 * as a SIGKILL between two steps would); NULL: none. use_exchange(false) takes the
 * fallback of two renames, as on a kernel without RENAME_EXCHANGE. */
enum { GR_REPLACE_STEP_ASIDE = 1, GR_REPLACE_STEP_IN_PLACE = 2 };
void gr_replace_set_hook(void (*hook)(int step));
void gr_replace_use_exchange(bool on);

/* Remove dir and everything in it, symbolic links not followed. */
void gr_replace_remove_tree(const char *dir);

#endif
