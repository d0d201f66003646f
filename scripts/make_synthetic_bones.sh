#!/usr/bin/env bash
# Regenerates cases/geometry/{ulna,radius}.stl, the synthetic forearm bones: a 30 000-point
# digitiser-like cloud per bone (implicit shaft, end bulges and radio-ulnar notches of geometry/synthetic.cpp,
# 0.05 mm Gaussian noise, 1 % outliers, fixed seeds, coordinates in mm) reconstructed by
# `mjm mesh reconstruct` and remeshed at 1 mm edges (the radio-ulnar contact patches are a few mm
# across). Needs a built ./build/bin/mjm.
set -euo pipefail
cd "$(dirname "$0")/.."
mjm=./build/bin/mjm
tmp=$(mktemp -d)
seed=11
for bone in ulna radius; do
  "$mjm" mesh synth "$bone" -o "$tmp/$bone.xyz" --points 30000 --noise 0.05mm --outliers 1 --seed $seed --unit mm
  "$mjm" mesh reconstruct "$tmp/$bone.xyz" --unit mm --edge 1mm -q -o "cases/geometry/$bone.stl"
  seed=$((seed + 1))
done
rm -rf "$tmp"
# Two spheres for the contact example (radius 20 mm at 1.2 mm edges, 40 mm at 2.4 mm edges).
tmp=$(mktemp -d)
"$mjm" mesh synth sphere:0.02 -o "$tmp/r20.xyz" --points 20000 --noise 0.01mm
"$mjm" mesh reconstruct "$tmp/r20.xyz" -q --edge 1.2mm -o cases/geometry/ball_r20.stl
"$mjm" mesh synth sphere:0.04 -o "$tmp/r40.xyz" --points 40000 --noise 0.01mm
"$mjm" mesh reconstruct "$tmp/r40.xyz" -q --edge 2.4mm -o cases/geometry/ball_r40.stl
rm -rf "$tmp"
# An acetabulum-like cup (inner radius 20.5 mm, outer 26 mm, 1.5 mm edges; exact tessellation)
# for the hip contact regression case.
"$mjm" mesh synth cup:0.0205,0.026 --mesh --edge 1.5mm -o cases/geometry/cup_r20.stl
