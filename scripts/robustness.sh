#!/usr/bin/env bash
# Fault campaigns of docs/robustness.md: one 100-run campaign per fault class, then the table.
# Usage: scripts/robustness.sh [LTSG_BINARY] [OUT_DIR]   (resumable: finished campaigns are kept)
set -euo pipefail
ltsg=${1:-build/apps/ltsg/ltsg}
out=${2:-out/robustness}
runs=${RUNS:-100}
mkdir -p "$out"

combo=(faults.j2=true faults.thrust_misalignment_deg=1.0
       faults.nav_position_sigma_km=1e-3 faults.nav_velocity_sigma_km_s=1e-6)

# name | scenario | governors | --set keys...
tight=(faults.tighten_cone_deg=1.0 faults.tighten_position_km=1e-3)
nav=(faults.nav_position_sigma_km=1e-3 faults.nav_velocity_sigma_km_s=1e-6)

# name | scenario | governors | --set keys...
cases=(
  "leo-nominal|leo|tsg|"
  "leo-j2|leo|tsg|faults.j2=true"
  "leo-j2-no-reanchor|leo|tsg|faults.j2=true faults.reanchor_every_s=0"
  "leo-j2-tight|leo|tsg|faults.j2=true ${tight[*]}"
  "leo-nav|leo|tsg|${nav[*]}"
  "leo-nav-unfiltered|leo|tsg|${nav[*]} faults.nav_process_sigma_km_s2=0"
  "leo-nav-tight|leo|tsg|${nav[*]} ${tight[*]}"
  "leo-thrust-scale|leo|tsg|faults.thrust_scale_sigma=0.02"
  "leo-thrust-scale-tight|leo|tsg|faults.thrust_scale_sigma=0.02 ${tight[*]}"
  "leo-misalign|leo|tsg|faults.thrust_misalignment_deg=1.0"
  "leo-misalign-tight|leo|tsg|faults.thrust_misalignment_deg=1.0 ${tight[*]}"
  "leo-delay|leo|tsg|faults.actuation_delay_steps=1"
  "leo-delay-uncompensated|leo|tsg|faults.actuation_delay_steps=1 faults.delay_compensation=false"
  "leo-combined|leo|tsg,ltsg|${combo[*]}"
  "leo-combined-tight-cone|leo|tsg,ltsg|${combo[*]} faults.tighten_cone_deg=1.0"
  "leo-combined-tight|leo|tsg,ltsg|${combo[*]} ${tight[*]}"
  "molniya-nominal|molniya|tsg|"
  "molniya-j2|molniya|tsg|faults.j2=true"
  "molniya-combined|molniya|tsg|${combo[*]}"
  "molniya-combined-tight|molniya|tsg,ltsg|${combo[*]} ${tight[*]}"
  "molniya-combined-tight2|molniya|tsg,ltsg|${combo[*]} faults.tighten_cone_deg=1.0 faults.tighten_position_km=2e-3"
)

# The table was measured with the paper's Algorithm 1 rule (N1 = 5, N2 = 3, no extrapolation);
# docs/robustness.md gives the goal cases with the shipped rule too (RULE=shipped here).
paper_rule=(learning.hybrid_n1=5 learning.hybrid_n2=3 learning.hybrid_extrapolate=false)
[[ ${RULE:-paper} == shipped ]] && paper_rule=()

for c in "${cases[@]}"; do
  IFS='|' read -r name scenario governors keys <<<"$c"
  dir="$out/$name"
  if [[ -f "$dir/summary.json" ]]; then
    echo "== $name: done"
    continue
  fi
  sets=()
  for kv in $keys "${paper_rule[@]}"; do sets+=(--set "$kv"); done
  resume=()
  [[ -f "$dir/manifest.json" ]] && resume=(--resume)
  echo "== $name"
  "$ltsg" campaign "scenarios/$scenario.toml" --runs "$runs" --seed 1 --governor "$governors" \
    "${sets[@]}" "${resume[@]}" --out "$dir"
done
/usr/bin/python3 "$(dirname "$0")/robustness_table.py" "$out" | tee "$out/table.md"
