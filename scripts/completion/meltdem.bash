# bash completion for meltdem: its subcommands, their options, decks (*.in) for run and check,
# checkpoints (*.h5) for resume and info, and the deck commands for help (from `meltdem help`).
# Installed to share/bash-completion/completions/meltdem; to try it: source this file.
_meltdem() {
  local cur prev sub
  cur="${COMP_WORDS[COMP_CWORD]}"
  prev="${COMP_WORDS[COMP_CWORD-1]}"
  sub="${COMP_WORDS[1]}"
  if [ "$COMP_CWORD" -eq 1 ]; then
    mapfile -t COMPREPLY < <(compgen -W "run check resume info help version --version --help" -- "$cur")
    return
  fi
  case "$prev" in
    --out) mapfile -t COMPREPLY < <(compgen -d -- "$cur"); return ;;
    --var|--steps|--until-time) COMPREPLY=(); return ;;
  esac
  case "$sub" in
    run|check)
      if [[ "$cur" == -* ]]; then
        local opts="--var --help"
        [ "$sub" = run ] && opts="--out --var --quiet --help"
        mapfile -t COMPREPLY < <(compgen -W "$opts" -- "$cur")
      else
        mapfile -t COMPREPLY < <(compgen -f -X '!*.in' -- "$cur"; compgen -d -- "$cur")
      fi ;;
    resume|info)
      if [[ "$cur" == -* ]]; then
        local opts="--deck --help"
        [ "$sub" = resume ] && opts="--steps --until-time --out --quiet --allow-changed-files --help"
        mapfile -t COMPREPLY < <(compgen -W "$opts" -- "$cur")
      else
        mapfile -t COMPREPLY < <(compgen -f -X '!*.h5' -- "$cur"; compgen -d -- "$cur")
      fi ;;
    help)
      [ "$COMP_CWORD" -eq 2 ] || return
      local words
      words=$("${COMP_WORDS[0]}" help 2>/dev/null | tail -n +2)
      mapfile -t COMPREPLY < <(compgen -W "$words" -- "$cur") ;;
  esac
}
complete -o filenames -F _meltdem meltdem
