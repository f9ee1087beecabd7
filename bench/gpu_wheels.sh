#!/usr/bin/env bash
# Fetch, on a machine with the package index, the wheels a bare GPU image (Python 3.12 with PyTorch, no MuJoCo) needs
# for bench/gpu_check.sh, into .whl/ (git-ignored). dm_control's wheel is repacked without its `locomotion` package
# (83 MB of assets that fbpbrl never imports), so that everything fits the 64 MiB a device call can carry.
#   bash bench/gpu_wheels.sh            # then: bash bench/gpu_check.sh on the GPU machine, carrying .whl
set -euo pipefail
cd "$(dirname "$0")/.."
PY=$(command -v "${PY:-python3}")
rm -rf .whl && mkdir -p .whl
plat="--platform manylinux_2_28_x86_64 --platform manylinux_2_27_x86_64 --platform manylinux_2_24_x86_64 --platform manylinux_2_17_x86_64 --platform manylinux2014_x86_64 --platform any"
for pkg in mujoco==4.0.1 mujoco-core==4.0.1 dm-control==1.0.52 dm-env dm-tree labmaze glfw pyopengl; do
  $PY -m pip download -q --no-deps --only-binary=:all: --python-version 3.12 --implementation cp $plat -d .whl "$pkg"
done
# repack dm_control without dm_control/locomotion (a wheel is a zip; pip checks RECORD only for the files present)
w=$(ls .whl/dm_control-*.whl); tmp=$(mktemp -d)
(cd "$tmp" && $PY -m zipfile -e "$OLDPWD/$w" . && rm -rf dm_control/locomotion \
   && grep -v '^dm_control/locomotion/' dm_control-*.dist-info/RECORD > RECORD.new && mv RECORD.new dm_control-*.dist-info/RECORD \
   && rm "$OLDPWD/$w" && $PY -m zipfile -c "$OLDPWD/$w" dm_control dm_control-*.dist-info)
rm -rf "$tmp"
du -sh .whl; ls -la .whl
