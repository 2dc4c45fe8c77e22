#!/usr/bin/env bash
# Installs the Debian 12 packages zrak needs, only those that are missing.
# As root it runs apt-get itself (apt-get update first: a fresh machine's lists are empty);
# otherwise it prints the one command to run and fails.
# is needed only because OpenImageIO's CMake package refers to its binaries. oclgrind: the
# strict simulated OpenCL device the tests run every kernel on (tests/cli/oclgrind_test.sh).
# python3-distributed: Dask, which tools/zrak_farm.py spreads frames and samples over
# (tests/cli/farm.cmake runs it on a local cluster, under Debian's /usr/bin/python3).
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  pocl-opencl-icd ocl-icd-opencl-dev opencl-headers clinfo
  libassimp-dev libglm-dev libopenimageio-dev libpng-dev nlohmann-json3-dev
  catch2 libcli11-dev libembree-dev
  libglfw3-dev libimgui-dev
  xvfb xauth libgl1-mesa-dri libglx-mesa0 openimageio-tools fonts-dejavu-core
  oclgrind
  python3-distributed
)
# `install-deps.sh fuzz` (make fuzz): also clang-15, whose libclang-common-15-dev has libFuzzer.
if [ "${1:-}" = "fuzz" ]; then
  packages+=(clang-15)
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = "installed" ] || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: missing Debian packages: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: not root; run:"
  echo "  sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}"
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: installed ${#missing[@]} package(s)"
