/* tests/fuzz/fuzz_journal.c: libFuzzer target for the sweep journal's reader
 * (gr_sweep_journal_open: the header, the checksum of each line, the `chain` and `point`
 * records, a cut last line), with the fixed sweep and the two modes of fuzz_journal.h.
 *
 * Any return code is fine; a crash, a sanitizer report, a leak, a hang or a huge allocation
 * is a finding. Seeds: corpus/journal/ (records of both kinds, in the sealed mode).
 */
#include "fuzz_util.h"

#include "fuzz_journal.h"

int
LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fz_tmpdir();
    return 0;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char path[128], scratch[128];
    fz_path(path, sizeof path, "journal.txt");
    fz_path(scratch, sizeof scratch, "scratch.txt");
    fzj_build(path, scratch, data, size);
    gr_system sys = fzj_system();
    gr_sweep_cfg cfg = fzj_cfg();
    gr_sweep_journal *jr = gr_sweep_journal_open(path, &sys, &cfg);
    (void)gr_sweep_journal_close(jr);
    return 0;
}
