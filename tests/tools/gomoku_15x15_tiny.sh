#!/usr/bin/env bash
# tools/gomoku_15x15 on a tiny budget, an Arbor brain as the expert: the
# games stored whole (a sample each stone the brain chose), the net trained
# on the threat planes and playing, and a second run that adds nothing.
source "$(dirname "$0")/harness.sh"
brain="$arbor gomocup --engine threats --playouts 40 --threads 1 --seed {game}"
run() { ARBOR=$arbor PRESET=tiny TURN_MS_A=200 TURN_MS_B=300 bash "$here/tools/gomoku_15x15" \
  "$out/run" "$brain" 3 2; }
run > "$out/first.txt" 2>&1 || { cat "$out/first.txt"; fail "the first run failed"; }
db=$out/run/gomoku15.sqlite
q() { sqlite3 "$db" "$1"; }
[[ $(q "SELECT count(*) FROM games WHERE source = 'expert'") == 3 ]] || fail "not 3 expert games"
[[ $(q "SELECT group_concat(worker || ':' || n) FROM (SELECT worker, count(*) n FROM games GROUP BY worker ORDER BY worker)") == "brain200:2,brain300:1" ]] ||
  fail "the workers did not play their halves"
# Each game's samples are its stones but the opening's three.
[[ $(q "SELECT count(*) FROM games WHERE samples != length - 3") == 0 ]] || fail "a game's samples are not its chosen stones"
[[ $(q "SELECT sum(samples) FROM games") == $(q "SELECT count(*) FROM samples") ]] || fail "samples missing"
net=$out/run/gomoku15-models/gen-0001.arbnn
[[ -f $net ]] || { cat "$out/first.txt"; fail "no net"; }
"$arbor" nn info "$net" > "$out/info.txt"
grep -q "gomoku 12x15x15 225" "$out/info.txt" || { cat "$out/info.txt"; fail "the net does not read the 12 threat planes"; }
reply=$(printf 'START 15\nINFO timeout_turn 300\nBEGIN\nEND\n' | "$arbor" gomocup --engine zero --model "$net" --playouts 30)
[[ $reply == $'OK\n'[0-9]*,[0-9]* ]] || fail "the net's brain answered '$reply'"
run > "$out/second.txt" 2>&1 || { cat "$out/second.txt"; fail "the second run failed"; }
[[ $(q "SELECT count(*) FROM games") == 3 ]] || fail "the second run added games"
[[ ! -f $out/run/gomoku15-models/gen-0002.arbnn ]] || fail "the second run trained again"
echo "gomoku 15x15 tiny: passed"
