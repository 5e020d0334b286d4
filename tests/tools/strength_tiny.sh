#!/usr/bin/env bash
# tools/strength on a tiny budget: two games against GNU Go, colours
# alternating, decided by the scorer, the table read back against the
# stored games, and a second run that plays nothing again.
source "$(dirname "$0")/harness.sh"
run() { python3 "$here/tools/strength" --arbor "$arbor" --out "$out" --games 2 --playouts 30 \
  --level 1 --engine-args "--resign-winrate 0" "$@"; }
run > "$out/first.txt"
db=$out/30playouts/results.sqlite
q() { sqlite3 "$db" "$1"; }
[[ $(q "SELECT count(*) FROM match_games") == 2 ]] || fail "not 2 games"
[[ $(q "SELECT count(DISTINCT black) FROM match_games") == 2 ]] || fail "colours did not alternate"
# Games that ended on the board were decided by the scorer, not by Arbor alone.
[[ $(q "SELECT count(*) FROM match_games WHERE reason LIKE '%scored by area%' AND reason NOT LIKE '%scorer%'") == 0 ]] ||
  fail "a counted game bypassed the scorer"
# A draw (jigo: komi 7 on 81 points) is half a point.
points=$(printf '%g' "$(q "SELECT sum(CASE winner WHEN 'a' THEN 1.0 WHEN 'b' THEN 0.0 ELSE 0.5 END) FROM match_games")")
grep -Eq "^30 playouts +gnugo1 +$points of 2 " "$out/first.txt" || { cat "$out/first.txt"; fail "table is not the stored $points of 2"; }
counted=$(q "SELECT count(*) FROM match_games WHERE reason LIKE '%scored by area%'")
grep -Eq " [0-9]+/$counted +[0-9.]+ +[0-9.]+\$" "$out/first.txt" || fail "scorer column is not over the $counted counted games (then both sides' s/move)"
# Naming the one reference already played is the same check, played no more.
run --opponents gnugo > "$out/second.txt"
grep -q "arbor against gnugo1: 2 games stored" "$out/second.txt" || fail "the second run played again"
[[ $(q "SELECT count(*) FROM match_games") == 2 ]] || fail "the second run added games"
# Pachi asked for without its binary is refused by name, before any game.
if run --opponents pachi > "$out/third.txt" 2>&1; then fail "--opponents pachi ran without --pachi"; fi
grep -q "give the Pachi binary with --pachi" "$out/third.txt" || { cat "$out/third.txt"; fail "no clear error"; }
[[ $(q "SELECT count(*) FROM match_games") == 2 ]] || fail "the refused run added games"
echo "strength tiny: passed"
