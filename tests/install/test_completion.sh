#!/usr/bin/env bash
# Bash completion (cli/completion/crisp.bash) against the real binary: subcommands, nested
# subcommands, options of a subcommand, robot names after --robot, files elsewhere.
# Usage: test_completion.sh COMPLETION_SCRIPT CRISP_BINARY
set -uo pipefail
script=$1 crisp=$2
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
# shellcheck source=/dev/null
source "$script"

complete_line() {  # words...; the last word is the one being completed
  COMP_WORDS=("$crisp" "$@")
  COMP_CWORD=$#
  COMPREPLY=()
  _crisp
  printf '%s\n' "${COMPREPLY[@]}"
}
expect() {  # description, word expected, words...
  local description=$1 expected=$2
  shift 2
  local got
  got=$(complete_line "$@")
  grep -qx -- "$expected" <<<"$got" || fail "$description: '$expected' not among: $(tr '\n' ' ' <<<"$got")"
}
refuse() {  # description, word not expected, words...
  local description=$1 unexpected=$2
  shift 2
  grep -qx -- "$unexpected" <<<"$(complete_line "$@")" && fail "$description: offered '$unexpected'"
}

expect "subcommand prefix" run ru
expect "every subcommand from nothing" identify-friction ""
refuse "the hidden completion command" __complete ""
refuse "prefix filters" robots ru
expect "nested subcommand" controllers bench ""
expect "option of run" --robot run --rob
expect "option of run" --duration run --dur
expect "global option in a subcommand" --data-dir run --data
# The preset file's options, on every command that takes --config.
for sub in run excite; do
  expect "preset file option of $sub" --controller "$sub" --contr
  expect "preset file option of $sub" --joint-prefix "$sub" --joint
done
refuse "another subcommand's option" --leader-preset run --lead
expect "robot names after --robot" fr3 run --robot ""
expect "robot names after --robot" iiwa14 run --duration 3 --robot i
refuse "no robot names after a file option" fr3 identify-friction --out ""
expect "the replay command" view vi
expect "option of view" --demo view run.csv --de
expect "robot names after view --robot" fr3 view run.csv --robot ""
expect "the live view on teleop" --view-control teleop fr3:sim fr3:sim --view-c

# Every subcommand `crisp --help` lists is offered.
while read -r name; do
  expect "subcommand of crisp --help" "$name" ""
done < <("$crisp" --help | awk '/^Subcommands:/ {on = 1; next} on && NF {print $1}')

if ((failures > 0)); then exit 1; fi
echo "PASS: completion"
