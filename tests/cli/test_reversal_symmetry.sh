# Shear reversal at phi = 0.45 over 3 replicas: after the reversal the viscosity drops
# (the microstructure built by the forward shear is undone), then recovers; after recovery
# its plateau equals the forward steady eta_r within 2 combined standard errors (the
# reversed flow is the forward one mirrored: the same steady state). Also checks the
# minimum lies below the forward value and the recovery happens within the reversed strain.
source "$(dirname "$0")/lib.sh"

db="$WORK/reversal.db"
cat > "$WORK/reversal.json" <<'JSON'
{"name": "reversal_symmetry",
 "base": {"a_over_L": 0.085, "stiffness_number": 1e-4, "stokes_number": 0.05, "mu": 0.1,
          "phi": 0.45, "protocol": "reversal", "reversal_strain": 3, "strain": 4,
          "seed": 4242},
 "replicas": 3}
JSON
"$BIN" run "$WORK/reversal.json" --db "$db" --jobs 2 > "$WORK/run.out" 2>&1 ||
  fail "run: $(tail -n 5 "$WORK/run.out")"
"$BIN" flow-curve --db "$db" --campaign reversal_symmetry --json > "$WORK/fc.json" ||
  fail "flow-curve"
"$BIN" flow-curve --db "$db" --campaign reversal_symmetry --plot "$WORK/reversal.png" \
  > "$WORK/fc.txt" || fail "flow-curve --plot"
cat "$WORK/fc.txt"
python3 - "$WORK/fc.json" <<'PY' || fail "reversal not symmetric"
import json, sys
r = json.load(open(sys.argv[1]))["reversals"][0]
f, m, p = r["forward_eta_r"], r["minimum"], r["plateau"]
print(f"forward {f['mean']:.4g} +- {f['std_error']:.2g}, minimum {m['mean']:.4g} at strain "
      f"{r['minimum_strain']['mean']:.3g}, plateau {p['mean']:.4g} +- {p['std_error']:.2g}, "
      f"{r['plateau_difference_sigmas']:.2f} sigma, recovered {r['n_recovered']} of {r['n_replicas']}")
assert r["n_replicas"] == 3
assert m["mean"] < f["mean"], "no drop after the reversal"
assert r["n_recovered"] == r["n_replicas"], "not recovered within the reversed strain"
assert abs(r["plateau_difference_sigmas"]) <= 2, "plateau differs from the forward value"
PY
if command -v gnuplot >/dev/null; then [ -s "$WORK/reversal.png" ] || fail "no figure"; fi
echo "ok: reversal symmetric"
