#!/usr/bin/env bash
# Redraw the README's pictures (docs/img/) from the bundled scenarios.  No hastar run writes into docs/img/
# on its own: every run's files go to its output folder (outputs/<name>/ by default, ignored by git), so
# re-planning a scenario never removes a picture the README shows.  Run from anywhere: bash docs/img/regenerate.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
hastar plan scenarios/paper_reverse_parking.yaml --out "$tmp/paper" --quiet
cp "$tmp/paper/maneuver.gif" docs/img/paper_maneuver.gif
cp "$tmp/paper/steering.png" docs/img/paper_steering.png
cp "$tmp/paper/primitives.png" docs/img/paper_primitives.png
hastar plan scenarios/tpcap/case1.yaml --out "$tmp/case1" --quiet
cp "$tmp/case1/path.png" docs/img/tpcap_case1_path.png
cp "$tmp/case1/steering.png" docs/img/tpcap_case1_steering.png
hastar sweep scenarios/paper_reverse_parking.yaml --out "$tmp/sweep" --workers 2 --quiet
cp "$tmp/sweep/sweep.png" docs/img/paper_sweep.png
ls -l docs/img/
