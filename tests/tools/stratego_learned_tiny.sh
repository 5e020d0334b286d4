#!/usr/bin/env bash
# Stratego's learning pipeline on a tiny budget: SO-ISMCTS games stored as
# samples, `arbor train` on them, and the ladder with the learned rung on
# the net it wrote.
source "$(dirname "$0")/harness.sh"
db=$out/stratego.sqlite
"$arbor" match --game stratego --black ismcts:40 --white ismcts:40 --games 4 --setups guarded \
  --store "$db" > "$out/match.txt"
[[ $(sqlite3 "$db" "SELECT count(*) FROM games WHERE source = 'stratego'") == 4 ]] || fail "not 4 games stored"
[[ $(sqlite3 "$db" "SELECT count(*) FROM samples") -gt 40 ]] || fail "too few samples"
if "$arbor" match --game stratego --black ismcts:40 --white ismcts:40 --games 2 --store "$db" \
  > "$out/uniform.txt" 2>&1; then fail "uniform setups were stored"; fi
grep -q "guarded setups" "$out/uniform.txt" || { cat "$out/uniform.txt"; fail "no clear error"; }
# The conduct belief from the same games, measured on the newest, and a
# searcher dealing by it.
"$arbor" belief-train --db "$db" --out "$out/belief.txt" --holdout 1 > "$out/belief.txt.log"
grep -Eq "held out, per hidden piece: log-loss [0-9.]+ nats learned, [0-9.]+ uniform" "$out/belief.txt.log" ||
  { cat "$out/belief.txt.log"; fail "no held-out figures"; }
"$arbor" match --game stratego --black "ismcts:playouts=40,belief=$out/belief.txt" --white pimc:40 --games 2 \
  --setups guarded > /dev/null || fail "a searcher could not deal by the learned belief"
if "$arbor" belief-train --db "$db" --out "$out/b2.txt" --holdout 4 2> "$out/b2.err"; then
  fail "held out every game"
fi
grep -q "not more than --holdout 4" "$out/b2.err" || { cat "$out/b2.err"; fail "no clear error"; }
"$arbor" train --game stratego --db "$db" --steps 10 --batch 16 > "$out/train.txt"
grep -q "train: generation 0 -> 1" "$out/train.txt" || { cat "$out/train.txt"; fail "no generation 1"; }
model=$out/stratego-models/gen-0001.arbnn
[[ -f $model ]] || fail "no net at $model"
# The Zero loop goes on from a shipped net (generation 0 of its store is a
# copy), a generation at a time, and resumes where it stopped.
zero=$out/zero
INIT=$model STEPS=2 BATCH=8 EVAL=2 EVAL_MS=5 bash "$here/tools/stratego_zero" "$zero" 2 2 20 \
  > "$out/zero.txt"
q() { sqlite3 "$zero/stratego.sqlite" "$1"; }
[[ $(q "SELECT count(*) FROM models WHERE generation = 0 AND metrics LIKE '%copy of $model%'") == 1 ]] ||
  fail "generation 0 is not the given net"
[[ $(q "SELECT group_concat(worker) FROM (SELECT worker FROM games ORDER BY worker)") == gen0-0,gen0-1,gen1-0,gen1-1 ]] ||
  fail "not a game a worker and generation: $(q "SELECT group_concat(worker) FROM games")"
[[ $(q "SELECT count(*) FROM samples s JOIN games g ON g.id = s.game WHERE g.worker LIKE 'gen1-%'") -gt 10 ]] ||
  fail "too few samples of generation 1"
# Each sample carries its search's root value, which the trainer may mix
# into the value target (VALUE_TARGET_Q, used by the resumed run below).
[[ $(q "SELECT count(*) FROM samples WHERE root_value != 0 AND abs(root_value) <= 1") -gt 10 ]] ||
  fail "no root values stored"
grep -q "generation 2 against pimc:ms=5: [0-9.]* of 2" "$out/zero.txt" || { cat "$out/zero.txt"; fail "no evaluation"; }
# Self-play is gated: generation 1's games are played by whichever of
# generations 0 and 1 scored more against PIMC (1 on a tie).
score() { grep -Eo "^generation $1 against pimc:ms=5: [0-9.]+" "$zero/eval.log" | awk '{print $NF}'; }
s0=$(score 0) s1=$(score 1)
[[ -n $s0 && -n $s1 ]] || { cat "$zero/eval.log"; fail "generations 0 and 1 not both measured"; }
expected=1
awk -v a="$s0" -v b="$s1" 'BEGIN { exit !(a > b) }' && expected=0
grep -q "generation 1: 2 self-play games with .* (generation $expected)" "$out/zero.txt" ||
  { cat "$out/zero.txt" "$zero/eval.log"; fail "generation 1 did not play with the better of 0 and 1"; }
INIT=$model STEPS=2 BATCH=8 VALUE_TARGET_Q=0.5 bash "$here/tools/stratego_zero" "$zero" 3 2 20 \
  > "$out/zero2.txt"
[[ $(q "SELECT count(*) FROM games") == 6 && $(q "SELECT max(generation) FROM models") == 3 ]] ||
  { cat "$out/zero2.txt"; fail "the resumed loop did not play generation 2 alone and train 3"; }
bash "$here/tools/stratego_ladder" 2 20 guarded ismcts pimc "isnet:model=$model" > "$out/ladder.txt"
grep -Eq "a \(isnet:model=.*\) against b \(pimc\).*(reaches|below) 70%" "$out/ladder.txt" ||
  { cat "$out/ladder.txt"; fail "no learned rung"; }
grep -q "points below the oracle" "$out/ladder.txt" || { cat "$out/ladder.txt"; fail "no gap to the oracle"; }
echo "stratego learned tiny: passed"
