#!/bin/sh
# `dmiasim --version` and `--help` on the program and on every subcommand it lists.
# usage: help_test.sh DMIASIM VERSION
set -u
dmiasim=$1 version=$2
fail=0
v=$("$dmiasim" --version) || { echo "--version exited $?"; fail=1; }
[ "$v" = "dmiasim $version" ] || { echo "--version printed '$v', expected 'dmiasim $version'"; fail=1; }
top=$("$dmiasim" --help) || { echo "--help exited $?"; fail=1; }
# The subcommands as the top-level help lists them (the lines after "Subcommands:").
subs=$(printf '%s\n' "$top" | sed -n '/^Subcommands:/,$p' | sed -n 's/^  \([a-z][a-z-]*\) .*/\1/p')
[ -n "$subs" ] || { echo "no subcommands in --help:"; printf '%s\n' "$top"; exit 1; }
for want in run scen compare sweep report; do
  printf '%s\n' "$subs" | grep -qx "$want" || { echo "--help does not list '$want'"; fail=1; }
done
for s in $subs; do
  h=$("$dmiasim" "$s" --help 2>&1); rc=$?
  [ $rc -eq 0 ] || { echo "$s --help exited $rc"; fail=1; }
  printf '%s\n' "$h" | grep -q "^Usage: .*$s" || { echo "$s --help has no usage line:"; printf '%s\n' "$h"; fail=1; }
  h2=$("$dmiasim" "$s" -h 2>&1) || { echo "$s -h exited $?"; fail=1; }
  [ "$h" = "$h2" ] || { echo "$s -h differs from $s --help"; fail=1; }
done
# Bad command lines exit 2.
"$dmiasim" > /dev/null 2>&1; rc=$?; [ $rc -eq 2 ] || { echo "no subcommand exited $rc, expected 2"; fail=1; }
"$dmiasim" nosuch > /dev/null 2>&1; rc=$?; [ $rc -eq 2 ] || { echo "unknown subcommand exited $rc, expected 2"; fail=1; }
"$dmiasim" sweep --nosuch x > /dev/null 2>&1; rc=$?; [ $rc -eq 2 ] || { echo "unknown option exited $rc, expected 2"; fail=1; }
[ $fail -eq 0 ] && echo "ok: --version and --help on: $(echo $subs)"
exit $fail
