#!/usr/bin/env bash
# tools/tournament run again on tiny engines: the second run, asked for one
# game more a pair, plays exactly the missing game of each pair, numbered on.
source "$(dirname "$0")/harness.sh"
engines=("p10=$arbor gtp --playouts 10 --seed {game}" "p30=$arbor gtp --playouts 30 --seed {game}"
  "p60=$arbor gtp --playouts 60 --seed {game}")
run() { python3 "$here/tools/tournament" --arbor "$arbor" --size 5 --jobs 2 --out "$out" --games "$1" "${engines[@]}"; }
run 1 > "$out/first.txt"
[[ $(sqlite3 "$out/results.sqlite" "SELECT count(*) FROM match_games") == 3 ]] || fail "first run: not 3 games"
run 2 > "$out/second.txt"
[[ $(sqlite3 "$out/results.sqlite" "SELECT count(*) FROM match_games") == 6 ]] || fail "second run: not 6 games"
for pair in p10-p30 p10-p60 p30-p60; do
  [[ -f $out/sgf/$pair/game-0001.sgf && -f $out/sgf/$pair/game-0002.sgf ]] || fail "$pair: games 1 and 2 expected"
done
grep -q "game 2/2: a is White" "$out/second.txt" || fail "the resumed game is not game 2 with colours swapped"
! grep -q "game 1/" "$out/second.txt" || fail "the second run replayed game 1"
grep -q "p10 against p30 .* of 2" "$out/second.txt" || fail "no pair table"
run 2 > "$out/third.txt"
grep -q "p10 against p30: 2 games stored" "$out/third.txt" || fail "a complete pair was played again"
# A fourth engine added with --with: only its three pairs are played, and
# the table still has the pairs played before.
engines+=("p100=$arbor gtp --playouts 100 --seed {game}")
python3 "$here/tools/tournament" --arbor "$arbor" --size 5 --jobs 2 --out "$out" --games 2 \
  --with p100 "${engines[@]}" > "$out/fourth.txt"
[[ $(sqlite3 "$out/results.sqlite" "SELECT count(*) FROM match_games") == 12 ]] || fail "--with: not 6 new games"
! grep -q "p10 against p30: 2 games stored" "$out/fourth.txt" || fail "--with visited a pair without p100"
for pair in p10-p100 p30-p100 p60-p100; do
  [[ -f $out/sgf/$pair/game-0002.sgf ]] || fail "$pair: not played"
done
grep -q "p10 against p30 .* of 2" "$out/fourth.txt" || fail "--with: the earlier pairs left the table"
grep -q "^p100 .* 6\$" "$out/fourth.txt" || fail "--with: p100 not rated on its 6 games"
echo "tournament resume: passed"
