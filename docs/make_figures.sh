#!/usr/bin/env bash
# The README's opening pictures, regenerated: ./run.sh exec docs/make_figures.sh (from the repository root).
#   docs/readme_hand.png           the hand closed on the cylinder of config/scenarios/cylinder.yaml (grasp_figure)
#   docs/readme_stability_map.png  the paper's stability map of the stable design (stability_map)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin=install/hand_grasp/lib/hand_grasp
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$bin/grasp_figure" config/scenarios/cylinder.yaml --out "$tmp" > /dev/null
cp "$tmp/grasp1_hand.png" docs/readme_hand.png
"$bin/stability_map" --params config/hand_stable.yaml --png docs/readme_stability_map.png > /dev/null
echo "wrote docs/readme_hand.png, docs/readme_stability_map.png"
