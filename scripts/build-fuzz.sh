#!/usr/bin/env bash
# Configures and builds the libFuzzer harnesses (tests/fuzz) with clang into build-fuzz/ (or the
# directory given). A separate build: gcc cannot do -fsanitize=fuzzer. Uses ccache when the
# caller's environment sets it up (CMAKE_CXX_COMPILER_LAUNCHER).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build-fuzz}
launcher=()
if command -v ccache >/dev/null && [ -n "${CCACHE_DIR:-}" ]; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
CC=clang CXX=clang++ cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHIL_FUZZ=ON "${launcher[@]}" >/dev/null
cmake --build "$build_dir" -j"$(nproc)" --target fuzzers
