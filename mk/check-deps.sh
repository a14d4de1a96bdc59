#!/bin/sh
# mk/check-deps.sh: probe every dependency in mk/deps.txt and name any that is missing.
#
# Usage: mk/check-deps.sh [--install] CC
#   Exit 0 when every package's header compiles and links (or its file exists).
#   Otherwise print one line per missing package and exit 1; with --install, and
#   when run as root on a system with apt-get, install the missing packages first.
# The fast path compiles one program that includes every header; only when that
# fails is each package probed on its own, so a normal build pays one compile.
set -u
here=$(dirname "$0")
list="$here/deps.txt"
install=0
if [ "${1:-}" = "--install" ]; then install=1; shift; fi
cc=${1:-cc}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gearrig-deps.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT

# The roles probed: build and test; GR_DEPS_ROLES names others (install: `make install`,
# `make check`; format: `make format`; fuzz: `make deps`, `make fuzz`), so that a machine
# without the fuzzing or formatting tools still builds and tests.
roles=${GR_DEPS_ROLES:-build test}
entries() {
    grep -v '^[[:space:]]*#' "$list" | grep -v '^[[:space:]]*$' |
        awk -v roles="$roles" 'BEGIN { n = split(roles, r, " ")
                                       for (i = 1; i <= n; i++) ok[r[i]] = 1 }
                               ok[$2]'
}

# flags LIBS: the compile and link flags of a libs column on stdout: pkg-config's for
# pc:MODULE (fails when its .pc is missing, which comes with the -dev package), the column
# itself otherwise, nothing for "-". Without pkg-config only the header is probed, so that
# the one missing package named is pkg-config (its own entry), not every library.
flags() {
    case "$1" in
    -) ;;
    pc:*) command -v pkg-config >/dev/null 2>&1 || return 0
          pkg-config --cflags --libs "${1#pc:}" 2>/dev/null ;;
    *) printf '%s\n' "$1" ;;
    esac
}

# probe_one PROBE LIBS: succeed when the header compiles and links, or the file exists.
probe_one() {
    case "$1" in
    \<*)
        hdr=$(printf '%s' "$1" | tr -d '<>')
        # cmocka.h needs these three before it; they are harmless for the others.
        printf '#include <stdarg.h>\n#include <stddef.h>\n#include <setjmp.h>\n#include <stdint.h>\n#include <%s>\nint main(void) { return 0; }\n' "$hdr" >"$tmp/p.c"
        libs=$(flags "$2") || return 1
        # shellcheck disable=SC2086
        $cc "$tmp/p.c" -o "$tmp/p" $libs -lm >/dev/null 2>&1 ;;
    /*)
        # shellcheck disable=SC2086
        for f in $1; do [ -e "$f" ] && return 0; done
        return 1 ;;
    esac
}

all_ok() {
    : >"$tmp/all.c"; alllibs=
    printf '#include <stdarg.h>\n#include <stddef.h>\n#include <setjmp.h>\n#include <stdint.h>\n' >>"$tmp/all.c"
    while read -r pkg role probe libs; do
        case "$probe" in
        \<*) printf '#include %s\n' "$probe" >>"$tmp/all.c"
             f=$(flags "$libs") || return 1
             alllibs="$alllibs $f" ;;
        /*)  probe_one "$probe" - || return 1 ;;
        esac
    done <<LIST
$(entries)
LIST
    printf 'int main(void) { return 0; }\n' >>"$tmp/all.c"
    # shellcheck disable=SC2086
    $cc "$tmp/all.c" -o "$tmp/all" $alllibs -lm >/dev/null 2>&1
}

missing() {
    entries | while read -r pkg role probe libs; do
        probe_one "$probe" "$libs" || printf '%s\n' "$pkg"
    done
}

if ! command -v "$cc" >/dev/null 2>&1; then
    echo "gearrig: C compiler not found: '$cc' (install gcc and make)" >&2
    exit 1
fi
all_ok && exit 0
miss=$(missing | sort -u | tr '\n' ' ')
if [ -z "$miss" ]; then
    # Each probe passes alone but not together: report it rather than guess.
    echo "gearrig: dependencies pass one by one but not together; see $list" >&2
    exit 1
fi
for p in $miss; do echo "gearrig: missing dependency: '$p'" >&2; done
if [ "$install" = 1 ] && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "gearrig: installing: $miss" >&2
    # shellcheck disable=SC2086
    DEBIAN_FRONTEND=noninteractive apt-get update -q >&2 &&
        DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $miss >&2 || exit 1
    all_ok && exit 0
    echo "gearrig: dependencies still missing after install: $(missing | tr '\n' ' ')" >&2
    exit 1
fi
echo "gearrig: run 'make deps' as root, or: apt-get install $(entries | awk '{print $1}' | sort -u | tr '\n' ' ')" >&2
exit 1
