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
  local opts glob
  case "$sub" in
    run) opts="--out --var --quiet --help" glob='*.in' ;;
    check) opts="--var --help" glob='*.in' ;;
    resume) opts="--steps --until-time --out --quiet --allow-changed-files --help" glob='*.h5' ;;
    info) opts="--deck --help" glob='*.h5' ;;
    help)
      [ "$COMP_CWORD" -eq 2 ] || return
      mapfile -t COMPREPLY < <(compgen -W "$("${COMP_WORDS[0]}" help 2>/dev/null | tail -n +2)" -- "$cur")
      return ;;
    *) return ;;
  esac
  if [[ "$cur" == -* ]]; then
    mapfile -t COMPREPLY < <(compgen -W "$opts" -- "$cur")
  else
    mapfile -t COMPREPLY < <(compgen -f -X "!$glob" -- "$cur"; compgen -d -- "$cur")
  fi
}
complete -o filenames -F _meltdem meltdem
