#!/bin/sh
# mk/man.sh: the man page gearrig.1, made by help2man from the program's --help.
#
# Usage: mk/man.sh PROGRAM PKGDATADIR OUT
# The page holds `gearrig --help` (DESCRIPTION), then a COMMANDS section with each
# subcommand's --help as printed, then mk/gearrig.h2m (ENVIRONMENT, FILES, DEFAULT
# INPUTS) with @PKGDATADIR@ filled in. help2man takes its SYNOPSIS from a "Usage:" line;
# gearrig prints "usage:" (tested as such), so help2man runs a wrapper that capitalises
# it (and gives the second usage line the "or:" help2man knows). GEARRIG_DATADIR is unset,
# so that the page names the compiled-in data dir.
set -eu
prog=$1; pkgdatadir=$2; out=$3
here=$(dirname "$0")
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gearrig-man.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
case "$prog" in /*) ;; *) prog=$(pwd)/$prog ;; esac
unset GEARRIG_DATADIR

cat >"$tmp/gearrig" <<WRAP
#!/bin/sh
if [ "\$1" = --help ]; then
    "$prog" --help | sed -e '1s/^usage:/Usage:/' -e '2s/^  *gearrig /   or: gearrig /'
else
    exec "$prog" "\$@"
fi
WRAP
chmod +x "$tmp/gearrig"

sed "s|@PKGDATADIR@|$pkgdatadir|g" "$here/gearrig.h2m" >"$tmp/include.h2m"
{
    printf '[COMMANDS]\n'
    "$prog" --help | awk '/Commands:$/ { on = 1; next } on && /^  [a-z][a-z0-9-]* / { print $1 }' |
    while read -r c; do
        printf '.SS "gearrig %s"\n.nf\n' "$c"
        # roff: a backslash is \e, a line may not begin with . or '
        "$prog" "$c" --help | sed -e 's/\\/\\e/g' -e "s/^\\([.']\\)/\\\\\\&\\1/"
        printf '.fi\n'
    done
} >>"$tmp/include.h2m"
help2man --no-info --no-discard-stderr --include="$tmp/include.h2m" \
    --output="$tmp/gearrig.1" "$tmp/gearrig"
mv "$tmp/gearrig.1" "$out"
