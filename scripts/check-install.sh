#!/usr/bin/env bash
# Uses an installed spacedyn the way a user does, from a temporary prefix:
#   1. cmake --install BUILD_DIR --prefix TMP;
#   2. configures and builds the consumer project docs/examples/ (find_package(spacedyn),
#      target spacedyn::spacedyn) against it, runs it on the built-in rrc7 and on the
#      installed model file, and checks that it reports its checks passed;
#      the same project built with -fsanitize=address,undefined against the Release package;
#   3. compiles the README's quick-start snippet with the installed pkg-config file and runs it;
#   4. runs the installed tool (spacedyn --version);
#   5. if the build made the Python module, imports the installed copy and evaluates rrc7 with it
#      (and finds its type stubs installed beside it).
# usage: scripts/check-install.sh [BUILD_DIR]   (default: build; it must be built already)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/install
# Runs a command with its output in a log, shown only if it fails.
quiet() {
  "$@" >"$work/step.log" 2>&1 || { cat "$work/step.log" >&2; echo "check-install.sh: failed: $*" >&2; return 1; }
}

echo "== cmake --install $build --prefix $prefix"
quiet cmake --install "$build" --prefix "$prefix"

echo "== docs/examples against the installed package"
quiet cmake -S docs/examples -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix"
quiet cmake --build "$work/consumer"
for model in builtin "$prefix/share/spacedyn/models/rrc7.json"; do
  if [ "$model" = builtin ]; then set --; else set -- "$model"; fi
  "$work/consumer/consumer" "$@" | tee "$work/consumer.out"
  grep -qx 'consumer: all checks passed' "$work/consumer.out"
done

echo "== docs/examples with -fsanitize=address against the same (Release) package"
# (the library and the consumer agree on Eigen's allocator: EIGEN_MALLOC_ALREADY_ALIGNED=0)
quiet cmake -S docs/examples -B "$work/consumer-asan" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
quiet cmake --build "$work/consumer-asan"
ASAN_OPTIONS=halt_on_error=1 "$work/consumer-asan/consumer" | tee "$work/consumer-asan.out"
grep -qx 'consumer: all checks passed' "$work/consumer-asan.out"

echo "== README quick start with pkg-config"
bash scripts/extract-quickstart.sh README.md >"$work/quickstart.cpp"
pc=$(find "$prefix" -name spacedyn.pc)
[ -n "$pc" ] || { echo "check-install.sh: no spacedyn.pc installed" >&2; exit 1; }
# shellcheck disable=SC2046  # the flags are words
c++ -std=c++17 -O2 -Wall -Wextra -Wpedantic -Werror "$work/quickstart.cpp" -o "$work/quickstart" \
  $(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --cflags --libs spacedyn)
# (a shared libspacedyn in a non-system prefix is found through LD_LIBRARY_PATH, as a user would)
libdir=$(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --variable=libdir spacedyn)
LD_LIBRARY_PATH=$libdir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH} "$work/quickstart" >"$work/quickstart.out"
[ -s "$work/quickstart.out" ] || { echo "check-install.sh: the quick start printed nothing" >&2; exit 1; }
if grep -qiE 'nan|inf' "$work/quickstart.out"; then
  echo "check-install.sh: the quick start printed a non-finite number" >&2
  exit 1
fi
echo "quick start: $(wc -l <"$work/quickstart.out") lines of output"

echo "== installed tool"
"$prefix/bin/spacedyn" --version

if [ -d "$build/python/spacedyn" ]; then
  echo "== installed Python module"
  pydir=$prefix/lib/python3/dist-packages
  [ -d "$pydir/spacedyn" ] || { echo "check-install.sh: no $pydir/spacedyn installed" >&2; exit 1; }
  for stub in py.typed _spacedyn/__init__.pyi _spacedyn/batch.pyi _spacedyn/reference.pyi; do  # the type stubs beside it
    [ -f "$pydir/spacedyn/$stub" ] || { echo "check-install.sh: no $pydir/spacedyn/$stub installed" >&2; exit 1; }
  done
  (cd "$work" && PYTHONPATH=$pydir /usr/bin/python3 -c '
import sys, numpy as np, spacedyn as sd
assert sd.__file__.startswith(sys.argv[1]), sd.__file__
model = sd.Model(sd.rrc7_parameters())
data, state = sd.Data(model), sd.State(model)
state.q = sd.rrc7_q_init1()
HH = sd.inertia_matrix(model, data, state)
assert HH.shape == (13, 13) and np.isfinite(HH).all() and np.allclose(HH, HH.T)
J = sd.generalized_jacobian(model, data, state, 0)
print("python:", repr(model), "J_GJ", J.shape)
' "$pydir")
fi
echo "check-install.sh: ok"
