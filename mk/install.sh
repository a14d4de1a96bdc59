#!/bin/sh
# mk/install.sh: `make install` and `make uninstall`.
#
# Usage: mk/install.sh install|uninstall, run from the source tree, with the locations in
# the environment as the Makefile passes them: DESTDIR (may be empty), BINDIR, LIBDIR,
# INCLUDEDIR, PKGCONFIGDIR, MANDIR, BASHCOMPDIR, PKGDATADIR, and INST, the folder of the
# files built for this installation (gearrig, libgearrig.a, gearrig.pc, gearrig.1,
# gearrig.bash).
#
# install puts the program in BINDIR, libgearrig.a in LIBDIR, include/gearrig/*.h in
# INCLUDEDIR/gearrig, gearrig.pc in PKGCONFIGDIR, the man page in MANDIR/man1, the bash
# completion in BASHCOMPDIR, and configs/, rigdata/ and examples/ in PKGDATADIR. Each
# file it writes is listed, as installed (DESTDIR not included), in
# PKGDATADIR/installed-files as it goes, so that even an install that failed halfway
# can be undone. An install over a previous one first removes the previous one's files:
# a file since gone from the source tree does not stay behind unlisted.
# uninstall removes exactly the listed files and the list, then those of gearrig's own
# folders (PKGDATADIR and below, INCLUDEDIR/gearrig) that are left empty; files added
# there by hand stay, and so do shared folders (bin, lib, man1, ...).
set -eu
mode=${1:-}
d=${DESTDIR:-}
list=$PKGDATADIR/installed-files

uninstall() {
    if [ ! -f "$d$list" ]; then
        echo "gearrig: nothing to uninstall (no list of installed files): '$d$list'"
        return 0
    fi
    n=0
    while IFS= read -r f; do
        [ -n "$f" ] || continue
        if [ -f "$d$f" ] || [ -L "$d$f" ]; then rm -f "$d$f"; n=$((n + 1)); fi
    done <"$d$list"
    rm -f "$d$list"
    if [ -d "$d$PKGDATADIR" ]; then
        find "$d$PKGDATADIR" -depth -type d -empty -exec rmdir {} \;
    fi
    rmdir "$d$INCLUDEDIR/gearrig" 2>/dev/null || true # left when it holds files of others
    echo "gearrig: removed $n files listed in '$d$list'"
}

# put MODE SRC DEST: install one file and list it.
put() {
    install -d "$d${3%/*}"
    install -m "$1" "$2" "$d$3"
    printf '%s\n' "$3" >>"$d$list"
}

case "$mode" in
install)
    [ -f "$d$list" ] && uninstall >/dev/null
    install -d "$d$PKGDATADIR"
    : >"$d$list"
    put 755 "$INST/gearrig" "$BINDIR/gearrig"
    put 644 "$INST/libgearrig.a" "$LIBDIR/libgearrig.a"
    for h in include/gearrig/*.h; do put 644 "$h" "$INCLUDEDIR/gearrig/${h##*/}"; done
    put 644 "$INST/gearrig.pc" "$PKGCONFIGDIR/gearrig.pc"
    put 644 "$INST/gearrig.1" "$MANDIR/man1/gearrig.1"
    put 644 "$INST/gearrig.bash" "$BASHCOMPDIR/gearrig"
    find configs rigdata examples -type f ! -name '*.tmp.*' | LC_ALL=C sort |
        while IFS= read -r f; do put 644 "$f" "$PKGDATADIR/$f"; done
    echo "gearrig: installed $(wc -l <"$d$list") files, listed in '$d$list'"
    ;;
uninstall) uninstall ;;
*) echo "usage: mk/install.sh install|uninstall" >&2; exit 2 ;;
esac
