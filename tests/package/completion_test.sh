#!/usr/bin/env bash
# ctest bash_completion: cli/completion.bash completes subcommands and a
# subcommand's flags from the binary's --help. Usage: completion_test.sh SHADEDIFF COMPLETION
set -euo pipefail
binary=$1
completion=$2
if [ ! -f /usr/share/bash-completion/bash_completion ]; then
    echo "bash-completion is not installed (scripts/setup installs it)" >&2
    exit 1
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
ln -s "$binary" "$dir/shadediff"
export PATH="$dir:$PATH"
# shellcheck disable=SC1091
source /usr/share/bash-completion/bash_completion
# shellcheck disable=SC1090
source "$completion"
complete_words() {  # the words as typed, the last one being completed
    COMP_WORDS=("$@")
    COMP_CWORD=$(($# - 1))
    COMP_LINE="$*"
    COMP_POINT=${#COMP_LINE}
    COMPREPLY=()
    _shadediff
    printf '%s\n' "${COMPREPLY[@]}"
}
expect() {  # WORD must be among the completions of the rest
    local want=$1
    shift
    local got
    got=$(complete_words "$@")  # not piped into grep -q: its early exit is a SIGPIPE
    if ! grep -qx -- "$want" <<<"$got"; then
        echo "completing '$*': no '$want' in: $(tr '\n' ' ' <<<"$got")" >&2
        exit 1
    fi
}
expect compare shadediff com
expect scenes shadediff sce
expect --heatmap shadediff compare a.exr --hea
expect --perceptual shadediff compare --perc
expect --renderer shadediff render --rend
expect sphere-point shadediff render sphere-p
if grep -qx -- --renderer <<<"$(complete_words shadediff compare --hea)"; then
    echo "compare offers render's --renderer" >&2
    exit 1
fi
echo "bash completion: subcommands, flags and scene names complete"
