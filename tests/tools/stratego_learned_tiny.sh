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
"$arbor" train --game stratego --db "$db" --steps 10 --batch 16 > "$out/train.txt"
grep -q "train: generation 0 -> 1" "$out/train.txt" || { cat "$out/train.txt"; fail "no generation 1"; }
model=$out/stratego-models/gen-0001.arbnn
[[ -f $model ]] || fail "no net at $model"
# A run goes on from a shipped net: generation 0 of a new store is its copy.
"$arbor" match --game stratego --black ismcts:40 --white ismcts:40 --games 2 --setups guarded \
  --store "$out/more.sqlite" > /dev/null
"$arbor" train --game stratego --db "$out/more.sqlite" --init-model "$model" --steps 2 --batch 8 \
  > /dev/null
[[ $(sqlite3 "$out/more.sqlite" "SELECT count(*) FROM models WHERE generation = 0 AND metrics LIKE '%copy of $model%'") == 1 ]] ||
  fail "generation 0 is not the given net"
bash "$here/tools/stratego_ladder" 2 20 guarded ismcts pimc "isnet:model=$model" > "$out/ladder.txt"
grep -Eq "a \(isnet:model=.*\) against b \(pimc\).*(reaches|below) 70%" "$out/ladder.txt" ||
  { cat "$out/ladder.txt"; fail "no learned rung"; }
grep -q "points below the oracle" "$out/ladder.txt" || { cat "$out/ladder.txt"; fail "no gap to the oracle"; }
echo "stratego learned tiny: passed"
