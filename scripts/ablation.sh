#!/usr/bin/env bash
# The LEO ablation of docs/learning.md, flown in 100-run campaigns (seed 1). Resumable: rerun to
# continue.
#
#   scripts/ablation.sh                      # every variant (~25 min on 2 cores)
#   VARIANTS="lstm-physics mlp-current" scripts/ablation.sh
#
# Equal short budget: configs/leo.toml at EPOCHS epochs, every 2nd training window per epoch, flown
# under the paper's hybrid rule (N1 = 5, N2 = 3, no extrapolation), so only the network differs:
# lstm-physics (the shipped design), lstm-raw (the paper's raw ECI features), lstm-current
# (w = 1 everywhere), mlp-current (a feed-forward network on the current state), mlp-window (the
# same on the flattened w = 2 / 3 windows), increment (label t_back - t_back_prev, 40 epochs).
# Shipped budget and rule (configs/leo.toml as is, scenarios/leo.toml's rule): shipped (models/leo,
# not retrained) against mlp-current-full (the current-state MLP trained with the same config).
set -euo pipefail
cd "$(dirname "$0")/.."

LTSG=${LTSG:-build/apps/ltsg/ltsg}
OUT=${OUT:-out/ablation}
DATA=${DATA:-data/leo-500.h5}
RUNS=${RUNS:-100}
EPOCHS=${EPOCHS:-15}
JOBS=${JOBS:-$(nproc)}
VARIANTS=${VARIANTS:-"lstm-physics lstm-raw lstm-current mlp-current mlp-window increment shipped mlp-current-full"}
PAPER_RULE=(--set learning.hybrid_n1=5 --set learning.hybrid_n2=3 --set learning.hybrid_extrapolate=false)

[[ -x $LTSG ]] || { echo "ablation: $LTSG not built (make build)" >&2; exit 2; }
if [[ ! -f $DATA ]]; then
  "$LTSG" dataset scenarios/leo.toml --trajectories 500 --seed 1 --out "$DATA" --resume
fi
mkdir -p "$OUT/configs" "$OUT/models"

# variant -> "features architecture label epochs stride window_far window_near rule"
# (epochs and stride "cfg": configs/leo.toml's own; rule "paper" or "shipped")
spec() {
  case $1 in
    lstm-physics) echo "physics lstm t_back $EPOCHS 2 2 3 paper" ;;
    lstm-raw) echo "raw_eci lstm t_back $EPOCHS 2 2 3 paper" ;;
    lstm-current) echo "physics lstm t_back $EPOCHS 2 1 1 paper" ;;
    mlp-current) echo "physics mlp t_back $EPOCHS 2 1 1 paper" ;;
    mlp-window) echo "physics mlp t_back $EPOCHS 2 2 3 paper" ;;
    increment) echo "physics lstm increment 40 2 2 3 paper" ;;
    shipped) echo "physics lstm t_back cfg cfg 2 3 shipped" ;;
    mlp-current-full) echo "physics mlp t_back cfg cfg 1 1 shipped" ;;
    *) echo "ablation: unknown variant \"$1\"" >&2; exit 2 ;;
  esac
}

for v in $VARIANTS; do
  read -r features arch label epochs stride wfar wnear rule <<<"$(spec "$v")"
  cfg=$OUT/configs/$v.toml
  edits=(-e "s/^features = .*/features = \"$features\"\narchitecture = \"$arch\"\nlabel = \"$label\"/")
  # The table was measured in double, and raw ECI features need it (docs/learning.md).
  edits+=(-e "s/^precision = .*/precision = \"double\"/")
  [[ $epochs == cfg ]] || edits+=(-e "s/^max_epochs = .*/max_epochs = $epochs/")
  [[ $stride == cfg ]] || edits+=(-e "s/^train_stride = .*/train_stride = $stride/")
  sed "${edits[@]}" configs/leo.toml >"$cfg.tmp"
  mv "$cfg.tmp" "$cfg"
  windows=(--set learning.window_far="$wfar" --set learning.window_near="$wnear")
  rule_args=()
  [[ $rule == paper ]] && rule_args=("${PAPER_RULE[@]}")
  model=$OUT/models/$v
  [[ $v == shipped ]] && model=models/leo
  if [[ ! -f $model/model.json ]]; then
    echo "== $v: training ($features, $arch, label $label, $epochs epochs, w = 1 / $wfar / $wnear)"
    "$LTSG" train --data "$DATA" --scenario scenarios/leo.toml --config "$cfg" --out "$model" \
      --jobs "$JOBS" --resume "${windows[@]}"
  fi
  if [[ ! -f $OUT/$v/summary.json ]]; then
    echo "== $v: $RUNS-run campaign"
    resume=()
    [[ -d $OUT/$v ]] && resume=(--resume)
    "$LTSG" campaign scenarios/leo.toml --runs "$RUNS" --governor ltsg --seed 1 --jobs "$JOBS" \
      --models "$model" --out "$OUT/$v" --quiet "${resume[@]}" "${windows[@]}" "${rule_args[@]}"
  fi
done

python3 - "$OUT" $VARIANTS <<'EOF'
import json, sys
out, variants = sys.argv[1], sys.argv[2:]
print("| variant | far test MAE (s) | near test MAE (s) | mean delta-V (km/s) | active updates "
      "| bisections avoided | successes | violations |")
print("|---|---|---|---|---|---|---|---|")
for v in variants:
    m = json.load(open("models/leo/model.json" if v == "shipped" else f"{out}/models/{v}/model.json"))
    mae = {p["phase"]: p["metrics"]["test_mae_s"] for p in m["phases"]}
    g = json.load(open(f"{out}/{v}/summary.json"))["governors"]["ltsg"]
    print(f"| {v} | {mae['far']:.3f} | {mae['near']:.4f} | {g['delta_v_mean_km_s']:.3f} "
          f"| {g['active_updates']:,} | {100 * g['bisections_avoided']:.1f} % "
          f"| {round(g['success_rate'] * g['runs'])} | {g['violations_total']} |")
EOF
