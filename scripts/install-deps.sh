#!/usr/bin/env bash
# Installs the Debian packages sketchnav needs (docs/architecture.md), only those missing.
# Idempotent: runs `apt-get update` at most once, and not at all when everything is present.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ccache
  libeigen3-dev libopencv-dev libcgal-dev libpcl-dev libceres-dev libdxflib-dev
  libpng-dev libjpeg62-turbo-dev libtiff-dev zlib1g-dev liblz4-dev
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev libcairo2-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  librosbag-storage-dev libstd-msgs-dev libsensor-msgs-dev libnav-msgs-dev
  libgeometry-msgs-dev libvisualization-msgs-dev python3-rosbag
  libmpich-dev
  python3-jsonschema python3-ezdxf python3-numpy
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
