#!/usr/bin/env bash
# The Python package's tests (crates/python/tests, pytest) in a virtual environment of their own
# holding only numpy, gymnasium and pytest, on the extension module of the workspace's release
# build: target/release/libarmgym_python.so, copied beside the package's Python files into the
# venv's site-packages as armgym/_armgym<EXT_SUFFIX>. Not `pip install ./crates/python`: maturin
# builds the one crate, whose dependency features differ from the workspace's, so it would
# compile Burn a second time (README, "Python"). Prints the time of each phase.
#   bash tests/python/run.sh      # after cargo build --release --workspace --all-targets
#   PYTHON=python3.12 bash tests/python/run.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}/release
PY=${PYTHON:-python3}
now() { date +%s.%N; }
lap() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
T0=$(now)
for f in "$TARGET/libarmgym_python.so" "$TARGET/armgym" "$TARGET/examples/stdio_server"; do
  [ -f "$f" ] || { echo "tests/python/run.sh: $f missing: run cargo build --release --workspace --all-targets" >&2; exit 2; }
done
WORK=$(mktemp -d /tmp/armgym-pytest.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
"$PY" -m venv "$WORK/venv"
"$WORK/venv/bin/pip" install -q --disable-pip-version-check numpy gymnasium pytest
echo "venv with numpy, gymnasium, pytest: $(lap "$T0") s"
SITE=$("$WORK/venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
EXT=$("$WORK/venv/bin/python" -c 'import sysconfig; print(sysconfig.get_config_var("EXT_SUFFIX"))')
cp -r crates/python/armgym "$SITE/armgym"
cp "$TARGET/libarmgym_python.so" "$SITE/armgym/_armgym$EXT"
T1=$(now)
# From the repository root, so that the package imported is the installed one.
"$WORK/venv/bin/pytest" -q -p no:cacheprovider crates/python/tests
echo "pytest: $(lap "$T1") s; tests/python/run.sh in all: $(lap "$T0") s"
