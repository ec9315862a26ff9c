#!/usr/bin/env bash
# Installs every Debian 12 package fcs needs to build, test and run.
# Idempotent: packages already present are skipped, so a second call is quick.
# Usage: launch_scripts/install_deps.sh [--no-engine]
#   --no-engine  leave out the Docker engine packages (the dev image of docker/Dockerfile)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config clang libclang-rt-14-dev
  libeigen3-dev libyaml-cpp-dev libcli11-dev libspdlog-dev
  libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev
  python3 python3-matplotlib
  libboost-dev libjs-dygraphs  # fcs_bridge: Boost.Beast/Asio (HTTP, WebSocket); the dashboard's charts (served from /usr/share/javascript)
  libncurses-dev tmux  # fcs_top's screen (ncurses); its test drives it in tmux (tests/dds/test_top.py)
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools libssl-dev openssl iproute2
  cyclonedds-dev cyclonedds-tools  # another vendor's DDS (C library + idlc): tests/dds/test_cyclone_interop.py
  zlib1g-dev libzstd-dev liblz4-dev  # fcs::mcap: CRC32, zstd and lz4 chunks of the MCAP recordings
  slurm-wlm munge  # a one-node Slurm (slurmctld, slurmd, sbatch, sacct) + its auth: tests/slurm/test_montecarlo_slurm.py
  chromium  # the dashboard's browser test, headless (tests/dashboard; playwright-core from npm drives it)
  socat  # private_netns.sh --forward: the host's 127.0.0.1:8765 into the set's namespace (demo.sh's live view)
)
# tests/mcap reads our MCAP files with npm's @mcap/core: Debian's nodejs + npm, unless a
# Node.js with npm is there already (another vendor's nodejs package conflicts with Debian's npm).
command -v node >/dev/null && command -v npm >/dev/null || packages+=(nodejs npm)
# Debian's Docker engine, Compose v1 and debootstrap (which makes the base image offline):
# tests/docker/test_docker_engine.py
engine_packages=(docker.io docker-compose debootstrap)
case "$*" in
  "") packages+=("${engine_packages[@]}") ;;
  --no-engine) ;;
  *) echo "install_deps.sh: the only option is --no-engine (got: $*)" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install_deps.sh: all ${#packages[@]} packages present"
  exit 0
fi

echo "install_deps.sh: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install_deps.sh: need root or sudo to apt-get install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=600 update -qq
"${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends "${missing[@]}"
