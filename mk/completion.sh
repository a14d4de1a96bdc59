#!/bin/sh
# mk/completion.sh: the bash completion of gearrig, made from the program's own help.
#
# Usage: mk/completion.sh PROGRAM >gearrig.bash
# The subcommands are the "  name  summary" lines of `PROGRAM --help`; each one's options
# are the -x and --word tokens of `PROGRAM NAME --help` (and --help, --version), and an option written as
# `--opt a|b|c` in its usage completes to those words. Made at build time, so that the
# completion cannot drift from the commands. Anything else completes to file names
# (complete -o default). The script needs nothing of the bash-completion package.
set -eu
prog=$1
cmds=$("$prog" --help | awk '/^Commands:|Commands:$/ { on = 1; next }
                              on && /^  [a-z][a-z0-9-]* / { print $1 }')
[ -n "$cmds" ] || { echo "gearrig: no commands in '$prog --help'" >&2; exit 1; }

cat <<'HEAD'
# bash completion for gearrig (made by mk/completion.sh from `gearrig --help` and each
# command's --help): subcommands, their options, the words of options with fixed choices;
# file names elsewhere.
_gearrig()
{
    local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}
    local cmd=${COMP_WORDS[1]} words=
    if [ "$COMP_CWORD" -eq 1 ]; then
HEAD
printf '        words="%s --help --version"\n' "$(echo $cmds)"
cat <<'MID'
    else
        case "$cmd $prev" in
MID
for c in $cmds; do
    "$prog" "$c" --help | awk -v c="$c" '
        { line = $0
          while (match(line, /--[a-z][a-z0-9-]* [a-z0-9-]+(\|[a-z0-9-]+)+/)) {
              t = substr(line, RSTART, RLENGTH); line = substr(line, RSTART + RLENGTH)
              split(t, p, " "); if (!(p[1] in seen)) { seen[p[1]] = 1; gsub(/\|/, " ", p[2])
              printf "        \"%s %s\") words=\"%s\" ;;\n", c, p[1], p[2] } } }'
done
cat <<'MID'
        esac
        if [ -z "$words" ] && [ "${cur#-}" != "$cur" ]; then
            case "$cmd" in
MID
for c in $cmds; do
    opts=$({ "$prog" "$c" --help | grep -oE '(^|[][ ,|(])--?[a-zA-Z][a-zA-Z0-9-]*' |
               sed 's/^[][ ,|(]//'; printf -- '--help\n--version\n'; } |
           LC_ALL=C sort -u | tr '\n' ' ' | sed 's/ $//')
    printf '            %s) words="%s" ;;\n' "$c" "$opts"
done
cat <<'TAIL'
            esac
        fi
    fi
    [ -n "$words" ] && COMPREPLY=($(compgen -W "$words" -- "$cur"))
    return 0
}
complete -o default -F _gearrig gearrig
TAIL
