#!/bin/sh
# Build the Modelica Reference FMUs for FMI 3.0 from their public sources (github
# modelica/Reference-FMUs), pinned to one commit, with the cmake and gcc of this machine.
#
#   scripts/build_reference_fmus.sh SOURCE_GIT_DIR OUT_DIR
#
# SOURCE_GIT_DIR: a clone (or a bare mirror) of modelica/Reference-FMUs holding commit
# $PIN. Nothing of it is committed here. The FMUs land in OUT_DIR/fmus/*.fmu (about 6 s).
# GCC 12 warns (-Werror) in Resource/model.c: warnings are not errors here; only the
# models the tests use are built.
set -eu
PIN=1258711a41e28b1c25e058abd04f6214beefa3cb
SRC=$1
OUT=$2
mkdir -p "$OUT"
if [ ! -d "$OUT/src" ]; then
  git clone -q "$SRC" "$OUT/src"
fi
git -C "$OUT/src" checkout -q "$PIN"
mkdir -p "$OUT/build"
cd "$OUT/build"
cmake "$OUT/src" -DFMI_VERSION=3 -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS=-Wno-error >/dev/null
make -j2 Feedthrough StateSpace Dahlquist BouncingBall VanDerPol Stair >/dev/null
mkdir -p "$OUT/fmus"
cp fmus/*.fmu "$OUT/fmus/"
