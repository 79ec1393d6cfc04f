#!/usr/bin/env bash
# usage: tools/regression_runs.sh BINARY OUTROOT -- the fixed short runs tools/compare_runs.py compares
set -e
B=$1; O=$2; mkdir -p $O
cd "$(dirname "$0")/.."
$B run --quiet --threads 1 --out $O/default --set time.cycles=0.25 > /dev/null &
$B run cases/open_windkessel.toml --quiet --threads 1 --out $O/open --set 'domain.cells=[32,96]' --set time.dt=1e-4 --set time.cycles=0.25 > /dev/null &
wait
$B run cases/womersley_bodyforce.toml --quiet --threads 1 --out $O/womib --set 'domain.cells=[32,128]' --set time.dt=1e-4 --set time.cycles=0.25 > /dev/null &
$B run cases/flows/womersley_channel.toml --quiet --threads 1 --out $O/womch > /dev/null &
$B run cases/flows/poiseuille_inlet_outlet.toml --quiet --threads 1 --out $O/pio > /dev/null &
wait
