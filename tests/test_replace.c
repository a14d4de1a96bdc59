/* tests/test_replace.c: a folder replaced whole (replace.h), under a kill between steps.
 *
 * A child process builds a new "report" and moves it over a previous one, and kills itself
 * with SIGKILL (which no handler can hold) right after a step of the move, as the test hook
 * lets it. With renameat2(RENAME_EXCHANGE) the destination then holds the new report whole
 * and the previous one is left under the child's temporary name; with the fallback of two
 * renames, killed after the first, the destination is empty and the previous report waits
 * at <dest>.old.PID. Either leftover belongs to a dead process, and the next
 * gr_replace_begin beside that destination removes it, while a leftover whose process
 * lives (pid 1) is kept.
 */
#include "testutil.h"

#include "gearrig/error.h"
#include "gearrig/replace.h"

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <sys/wait.h>

static void
kill_self(int step)
{
    if (step == GR_REPLACE_STEP_IN_PLACE || step == GR_REPLACE_STEP_ASIDE)
        raise(SIGKILL);
}

/* A report folder at path holding marker (its name as contents). */
static void
make_report(const char *path, const char *marker)
{
    assert_true(mkdir(path, 0755) == 0 || errno == EEXIST);
    tu_write(tu_path(path, "summary.json"), "{\"generated_by\": \"gearrig test\"}");
    tu_write(tu_path(path, marker), marker);
}

static bool
exists(const char *path)
{
    struct stat st;
    return lstat(path, &st) == 0;
}

/* The entry of dir whose name starts with prefix, into out; false when none. */
static bool
find_prefix(const char *dir, const char *prefix, char *out, size_t n)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    bool found = false;
    for (struct dirent *e; !found && (e = readdir(d));)
        if (strncmp(e->d_name, prefix, strlen(prefix)) == 0) {
            snprintf(out, n, "%s/%s", dir, e->d_name);
            found = true;
        }
    closedir(d);
    return found;
}

/* In a child: a new report over dest, killed after the move's first step. Returns its pid
 * once it has died of SIGKILL. */
static pid_t
killed_move(const char *dest, bool exchange)
{
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        char tmp[400];
        gr_replace_use_exchange(exchange);
        gr_replace_set_hook(kill_self);
        if (gr_replace_begin(dest, tmp, sizeof tmp) != GR_OK)
            _exit(90);
        make_report(tmp, "new");
        gr_replace_commit(tmp, dest);
        _exit(91); /* not reached: killed in the hook */
    }
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFSIGNALED(st));
    assert_int_equal(WTERMSIG(st), SIGKILL);
    return pid;
}

/* The next run beside dest removes the dead child's leftover, keeps pid 1's. */
static void
next_run_cleans(const char *dir, const char *dest, const char *leftover)
{
    char live[400], tmp[400];
    snprintf(live, sizeof live, "%s.old.1", dest);
    make_report(live, "kept");
    assert_int_equal(gr_replace_begin(dest, tmp, sizeof tmp), GR_OK);
    assert_false(exists(leftover));
    assert_true(exists(tu_path(live, "kept")));
    gr_replace_abort(tmp);
    assert_false(exists(tmp));
    (void)dir;
}

static void
test_an_exchange_killed_midway_leaves_the_new_report_whole(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char dest[300], prefix[64], leftover[400];
    snprintf(dest, sizeof dest, "%s/out", dir);
    make_report(dest, "old");
    pid_t pid = killed_move(dest, true);
    assert_true(exists(tu_path(dest, "new")));
    assert_false(exists(tu_path(dest, "old")));
    snprintf(prefix, sizeof prefix, "out.tmp.%ld.", (long)pid);
    assert_true(find_prefix(dir, prefix, leftover, sizeof leftover));
    assert_true(exists(tu_path(leftover, "old"))); /* the previous report, set aside */
    next_run_cleans(dir, dest, leftover);
    gr_replace_remove_tree(dir);
    free(dir);
}

static void
test_two_renames_killed_midway_leave_the_previous_report_aside(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char dest[300], leftover[400];
    snprintf(dest, sizeof dest, "%s/out", dir);
    make_report(dest, "old");
    pid_t pid = killed_move(dest, false);
    assert_false(exists(dest));
    snprintf(leftover, sizeof leftover, "%s.old.%ld", dest, (long)pid);
    assert_true(exists(tu_path(leftover, "old")));
    next_run_cleans(dir, dest, leftover);
    gr_replace_remove_tree(dir);
    free(dir);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_an_exchange_killed_midway_leaves_the_new_report_whole),
        cmocka_unit_test(test_two_renames_killed_midway_leave_the_previous_report_aside),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
