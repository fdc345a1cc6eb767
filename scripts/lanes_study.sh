#!/usr/bin/env bash
# The "Candidates in lanes" tables of docs/learning.md: the shipped models flown in 100-run
# campaigns with L lanes, under the scenario's rule and under the paper's Algorithm 1, TSG and
# L-TSG in one campaign (the same starts, the same machine load). Resumable: rerun to continue;
# the table goes to OUT/table.md (wall s: the campaign's).
#
#   scripts/lanes_study.sh                              # both orbits, seeds 1 and 7, L = 4
#   ORBITS=molniya SEEDS=1 LANES="1 2 4 8" scripts/lanes_study.sh
set -euo pipefail
cd "$(dirname "$0")/.."

LTSG=${LTSG:-build/apps/ltsg/ltsg}
OUT=${OUT:-out/lanes}
RUNS=${RUNS:-100}
JOBS=${JOBS:-$(nproc)}
ORBITS=${ORBITS:-"leo molniya"}
SEEDS=${SEEDS:-"1 7"}
LANES=${LANES:-"4"}
RULES=${RULES:-"scenario paper"}
PAPER_RULE=(--set learning.hybrid_n1=5 --set learning.hybrid_n2=3 --set learning.hybrid_extrapolate=false)

[[ -x $LTSG ]] || { echo "lanes_study: $LTSG not built (make build)" >&2; exit 2; }
mkdir -p "$OUT"
# campaign DIR ARGS...: one resumable campaign, its wall time in DIR/wall_s.
campaign() {
  local dir=$1
  shift
  [[ -f $dir/summary.json ]] && return 0
  echo "lanes_study: $LTSG $*"
  local start
  start=$(date +%s)
  "$LTSG" "$@" --runs "$RUNS" --jobs "$JOBS" --retain summary --out "$dir" --resume
  echo "$(($(date +%s) - start))" >"$dir/wall_s"
}
for orbit in $ORBITS; do
  for seed in $SEEDS; do
    for rule in $RULES; do
      for lanes in $LANES; do
        args=(campaign "scenarios/$orbit.toml" --seed "$seed" --governor tsg,ltsg
              --set "learning.hybrid_lanes=$lanes")
        [[ $rule == paper ]] && args+=("${PAPER_RULE[@]}")
        campaign "$OUT/$orbit-seed-$seed-$rule-lanes-$lanes" "${args[@]}"
      done
    done
  done
done

/usr/bin/python3 - "$OUT" <<'EOF'
import glob, json, os, sys
out = sys.argv[1]
rows = ["| orbit | seed | rule | lanes | successes TSG / L-TSG | violations | bisections avoided "
        "| verified / rejected | lane closer / farther | delta-V TSG / L-TSG (km/s) | ratio "
        "| mean update TSG / L-TSG (ms) | speed-up | worst update TSG / L-TSG (ms) | wall (s) |",
        "|---" * 15 + "|"]
for path in sorted(glob.glob(os.path.join(out, "*-lanes-*", "summary.json"))):
    name = os.path.basename(os.path.dirname(path))
    orbit, _, seed, rule, _, lanes = name.split("-")
    g = json.load(open(path, encoding="utf-8"))["governors"]
    t, l = g["tsg"], g["ltsg"]
    wall_file = os.path.join(os.path.dirname(path), "wall_s")
    wall = open(wall_file).read().strip() if os.path.exists(wall_file) else "?"
    rows.append(
        f"| {orbit} | {seed} | {rule} | {lanes} | {t['successes']} / {l['successes']} "
        f"| {t['violations_total'] + l['violations_total']} | {100 * l['bisections_avoided']:.1f} % "
        f"| {l['learned_verified']} / {l['learned_rejected']} "
        f"| {l.get('lane_closer_verified', 0)} / {l.get('lane_farther_verified', 0)} "
        f"| {t['delta_v_mean_km_s']:.3f} / {l['delta_v_mean_km_s']:.3f} "
        f"| {l['delta_v_mean_km_s'] / t['delta_v_mean_km_s']:.3f} "
        f"| {1e3 * t['update_time_mean_s']:.3f} / {1e3 * l['update_time_mean_s']:.3f} "
        f"| {t['update_time_mean_s'] / l['update_time_mean_s']:.2f}x "
        f"| {1e3 * t['update_time_max_s']:.1f} / {1e3 * l['update_time_max_s']:.1f} | {wall} |")
text = "\n".join(rows) + "\n"
open(os.path.join(out, "table.md"), "w").write(text)
print(text, end="")
EOF
