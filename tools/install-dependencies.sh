#!/usr/bin/env bash
# Installs what DAQM builds and runs with, from Debian 12's packages (run as root).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends \
  cmake make g++ \
  libcgal-dev libeigen3-dev libgmp-dev libmpfr-dev libboost-dev libtbb-dev \
  libcli11-dev nlohmann-json3-dev \
  libgtest-dev libbenchmark-dev \
  libopenmesh-dev \
  doxygen graphviz
