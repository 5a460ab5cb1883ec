# Adhesion (pair cohesion, adhesion_ratio = sigma_a / the point's stress) gives a yield
# stress. Under imposed stress at sigma = sigma_a / 100 the flow of phi = 0.5 arrests
# (flagged `arrested`), where the same stress without adhesion flows. Under imposed rate
# eta_r grows as the rate falls, i.e. as adhesion_ratio = sigma_a / (eta_f gamma_dot)
# grows: eta_r at ratio 30 is above ratio 0 by more than 3 combined standard errors (a
# Bingham fluid: eta_r = eta_inf + sigma_y / (eta_f gamma_dot)). Measured, N = 64:
# 37.3 +- 4.9 (0), 47.8 +- 5.0 (3), 174 +- 36 (30).
source "$(dirname "$0")/lib.sh"

db="$WORK/adhesion.db"
cat > "$WORK/stress.json" <<'JSON'
{"name": "adhesion_stress",
 "base": {"a_over_L": 0.1, "mu": 0.5, "phi": 0.5, "strain": 1, "control": "stress",
          "stress_stiffness_number": 1e-3, "stress_stokes_number": 0.5, "seed": 4242},
 "sweep": {"adhesion_ratio": [0, 100]}}
JSON
cat > "$WORK/rate.json" <<'JSON'
{"name": "adhesion_rate",
 "base": {"a_over_L": 0.1, "mu": 0.5, "phi": 0.5, "strain": 2,
          "stiffness_number": 1e-4, "stokes_number": 0.05, "seed": 4242},
 "sweep": {"adhesion_ratio": [0, 3, 30]}}
JSON
for c in stress rate; do
  "$BIN" run "$WORK/$c.json" --db "$db" --jobs 2 > "$WORK/$c.out" 2>&1 ||
    fail "$c run: $(tail -n 5 "$WORK/$c.out")"
done
grep -q "cohesion" "$WORK/adhesion.runs"/*/in.run || fail "no cohesion line rendered"
python3 - "$db" <<'PY' || fail "adhesion gives no yield stress"
import json, math, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
rows = {}
for campaign, point_json, status, eta, err, flags in db.execute(
        "SELECT r.campaign, p.point_json, r.status, r.eta_r, r.eta_r_err, r.quality_flags "
        "FROM results r JOIN points p ON p.point_hash = r.point_hash"):
    ratio = json.loads(point_json).get("adhesion_ratio", 0)
    rows[(campaign, ratio)] = (status, eta, err, flags or "")
    print(campaign, ratio, status, eta, err, flags)
assert all(r[0] == "done" for r in rows.values())
assert "arrested" in rows[("adhesion_stress", 100)][3], "no arrest below the yield stress"
assert "arrested" not in rows[("adhesion_stress", 0)][3], "arrest without adhesion"
(_, e0, s0, _), (_, e3, s3, _), (_, e30, s30, _) = (rows[("adhesion_rate", r)] for r in (0, 3, 30))
assert e30 - e0 > 3 * math.hypot(s0, s30), "eta_r does not grow as the rate falls"
assert e3 > e0 - 2 * math.hypot(s0, s3) and e30 > e3, "eta_r not increasing with the ratio"
PY
echo "ok: adhesion gives a yield stress"
