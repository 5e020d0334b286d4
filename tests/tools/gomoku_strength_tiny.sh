#!/usr/bin/env bash
# tools/gomoku_strength on a tiny budget: two games against pure MCTS from
# the first opening, one from each side, the table read back against the
# stored games, and a second run that plays nothing again.
source "$(dirname "$0")/harness.sh"
run() { python3 "$here/tools/gomoku_strength" --arbor "$arbor" --out "$out" --games 2 --playouts 300 \
  --pure-playouts 50 --timeout-turn 500 "$@"; }
run > "$out/first.txt"
db=$out/results.sqlite
q() { sqlite3 "$db" "$1"; }
[[ $(q "SELECT count(*) FROM match_games") == 2 ]] || fail "not 2 games"
[[ $(q "SELECT count(DISTINCT black) FROM match_games") == 2 ]] || fail "sides did not alternate"
[[ $(q "SELECT count(*) FROM match_games WHERE reason LIKE '%opening h8 h9 h10'") == 2 ]] ||
  fail "the two games were not both from the first opening"
[[ $(q "SELECT count(*) FROM match_games WHERE sgf LIKE '%;B[hh];W[hg];B[hf];W[%'") == 2 ]] ||
  fail "a record does not start with the opening"
points=$(printf '%g' "$(q "SELECT sum(CASE winner WHEN 'a' THEN 1.0 WHEN 'b' THEN 0.0 ELSE 0.5 END) FROM match_games")")
grep -Eq "^pure-mcts-50 +$points of 2 " "$out/first.txt" || { cat "$out/first.txt"; fail "table is not the stored $points of 2"; }
both=$(q "SELECT CASE WHEN sum(winner = 'a') = 2 THEN 1 ELSE 0 END FROM match_games")
grep -Eq " $both/1 +[0-9.]+ +[0-9.]+ +[0-9.]+\$" "$out/first.txt" || { cat "$out/first.txt"; fail "both-sides column is not $both/1"; }
run --opponents pure-mcts > "$out/second.txt"
grep -q "arbor against pure-mcts-50: 2 games stored" "$out/second.txt" || fail "the second run played again"
[[ $(q "SELECT count(*) FROM match_games") == 2 ]] || fail "the second run added games"
if run --opponents rapfi > "$out/third.txt" 2>&1; then fail "--opponents rapfi ran without --rapfi"; fi
grep -q "give the Rapfi brain with --rapfi" "$out/third.txt" || { cat "$out/third.txt"; fail "no clear error"; }
echo "gomoku strength tiny: passed"
