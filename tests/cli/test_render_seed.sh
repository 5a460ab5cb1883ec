# `render campaigns/seed.json --out X` gives the numbers of the seed paper's scripts.
source "$(dirname "$0")/lib.sh"

"$BIN" render "$SRC/campaigns/seed.json" --out "$WORK/seed" >/dev/null
dir=$(ls -d "$WORK"/seed/*/)
for line in "region reg prism 0 14.6381 0 14.6381 0 14.6381 0 0 0 units box" \
            "create_atoms 1 random 100 123456 NULL" "create_atoms 2 random 100 123457 NULL" \
            "set type 1 diameter 2.8" "set type 2 diameter 2" \
            "pair_coeff * * hooke 10000 0 tangential linear_history 7000 0 0.1" \
            "timestep 0.0001" "fix 2 all viscous 1.88496 scale 1 1.4" "run 1000000"; do
  grep -qxF "$line" "$dir/in.create" || fail "in.create lacks: $line"
done
for line in "pair_style hybrid/overlay granular lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0" \
            "pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 0.1" \
            "fix 2 all deform 1 xy erate 0.001 remap v" "run 30000000" "timestep 0.0001"; do
  grep -qxF "$line" "$dir/in.run" || fail "in.run lacks: $line"
done
echo "seed inputs reproduced in $dir"
