#!/usr/bin/env bash
# Installs everything ssrbias needs to build, test and draw figures, from
# Debian 12 packages. Run as root (or with sudo).
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends \
  build-essential cmake ninja-build pkg-config \
  libeigen3-dev libgeographiclib-dev \
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jre-headless \
  libgtest-dev libgmock-dev libbenchmark-dev libspdlog-dev libyaml-cpp-dev \
  libcpp-httplib-dev libsystemd-dev libcli11-dev nlohmann-json3-dev \
  libssl-dev openssl \
  python3 python3-matplotlib python3-numpy \
  tshark universal-ctags \
  valgrind \
  clang libclang-rt-14-dev
