# bash completion for shadediff (installed as
# share/bash-completion/completions/shadediff). The subcommands and each
# one's flags are read from the binary's own --help, so they never drift.
_shadediff() {
    local cur prev words cword
    _init_completion || return
    local sub="" i
    for ((i = 1; i < cword; i++)); do
        case "${words[i]}" in
            -*) ;;
            *) sub="${words[i]}"; break ;;
        esac
    done
    if [[ -z "$sub" ]]; then
        local subs
        subs=$("${words[0]}" --help 2>/dev/null |
            sed -n '/^Subcommands:/,$p' | awk 'NR > 1 && /^  [a-z]/ {print $1}')
        COMPREPLY=($(compgen -W "$subs --help --version" -- "$cur"))
        return
    fi
    case "$prev" in
        -o | --output | --json | --heatmap | --scale-bar | --side-by-side | --attribution | \
            --diff | --mask | --junit | --fragment | --vertex)
            _filedir
            return
            ;;
    esac
    if [[ "$cur" == -* ]]; then
        local flags
        flags=$("${words[0]}" "$sub" --help 2>/dev/null | grep -oE -- '(^|[ ,])-{1,2}[A-Za-z][A-Za-z0-9-]*' |
            sed 's/^[ ,]//' | sort -u)
        COMPREPLY=($(compgen -W "$flags" -- "$cur"))
        return
    fi
    if [[ "$sub" == render || "$sub" == check || "$sub" == run || "$sub" == sweep ||
        "$sub" == stability || "$sub" == camera || "$sub" == validate || "$sub" == animate || "$sub" == explore ]]; then
        local scenes
        scenes=$("${words[0]}" scenes 2>/dev/null | awk '/^[a-z]/ {print $1}')
        COMPREPLY=($(compgen -W "$scenes" -- "$cur"))
    fi
    _filedir
}
complete -F _shadediff shadediff
