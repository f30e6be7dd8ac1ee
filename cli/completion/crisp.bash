# bash completion for crisp: subcommands, options and robot names come from the binary
# itself (`crisp __complete`), so they always match the installed version.
_crisp() {
  local IFS=$'\n'
  local candidates
  candidates=$("${COMP_WORDS[0]}" __complete "$COMP_CWORD" -- "${COMP_WORDS[@]}" 2>/dev/null) || return
  COMPREPLY=($(compgen -W "$candidates" -- "${COMP_WORDS[COMP_CWORD]}"))
}
complete -o default -o bashdefault -F _crisp crisp
