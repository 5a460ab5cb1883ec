# Hard cases of stress-activated friction (critical load model), docs/physics.md.
# (1) sigma/sigma* = 1000 at phi = 0.58, mu = 1, imposed stress: every contact frictional,
#     the packing at or beyond its frictional jamming point. It ends without NaN or
#     blow-up: done (flowing or flagged arrested), finite stresses, and the mean overlap
#     stays below 1 % of a because sigma* is set against the imposed stress: the stiffness
#     number does not follow sigma/sigma* (no stiffness trap), so no soft_contacts flag.
# (2) The trap under imposed rate: thickening multiplies the stress by eta_r at a fixed
#     rate, so a soft stiffness number (1e-3) at phi = 0.58 and eta_f gamma_dot / sigma* =
#     10 leaves overlaps above 1 %: the point completes and is flagged soft_contacts.
source "$(dirname "$0")/lib.sh"

db="$WORK/hard.db"
cat > "$WORK/stress.json" <<'JSON'
{"name": "clm_stress_1000",
 "base": {"a_over_L": 0.1, "control": "stress", "stress_stiffness_number": 1e-2,
          "stress_stokes_number": 1, "friction_model": "critical_load", "mu": 1,
          "phi": 0.58, "stress_ratio": 1000, "strain": 0.3, "seed": 4242}}
JSON
cat > "$WORK/rate.json" <<'JSON'
{"name": "clm_rate_soft",
 "base": {"a_over_L": 0.1, "stiffness_number": 1e-3, "stokes_number": 0.05,
          "friction_model": "critical_load", "mu": 1, "phi": 0.58, "rate_ratio": 10,
          "strain": 0.5, "seed": 4242}}
JSON
for c in stress rate; do
  "$BIN" run "$WORK/$c.json" --db "$db" > "$WORK/$c.out" 2>&1 ||
    fail "$c run: $(tail -n 5 "$WORK/$c.out")"
done
bad=$(sqlite3 "$db" "SELECT count(*) FROM stress_samples WHERE abs(pxy) > 1e300 OR
                     pxy != pxy OR abs(pyy) > 1e300 OR pyy != pyy")
[ "$bad" = 0 ] || fail "$bad stored stresses are not finite"
sqlite3 "$db" "SELECT campaign, status, eta_r, quality_flags FROM results"
python3 - "$db" <<'PY' || fail "hard cases"
import json, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
rows = {c: (s, f or "", json.loads(a)) for c, s, f, a in db.execute(
    "SELECT r.campaign, r.status, r.quality_flags, p.analysis_json FROM results r "
    "JOIN point_results p ON p.run_id = r.run_id")}
for c, (s, f, a) in rows.items():
    overlap = a["contacts"]["mean_overlap_over_a"]
    print(f"{c}: {s}, flags [{f}], mean overlap {overlap:.3g} a, frictional share "
          f"{a['friction'].get('frictional_fraction')}")
    assert s == "done", c
s, f, a = rows["clm_stress_1000"]
assert a["contacts"]["mean_overlap_over_a"] < 0.01 and "soft_contacts" not in f
assert a["friction"]["frictional_fraction"] > 0.9, "sigma >> sigma*: nearly all frictional"
s, f, a = rows["clm_rate_soft"]
assert "soft_contacts" in f, "the stiffness trap is not reported"
PY
echo "ok: thickening hard cases"
