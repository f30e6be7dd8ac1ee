#!/usr/bin/env bash
# cpack -G DEB, then the packages unpacked into a temporary root (dpkg-deb -x) run there:
# crisp --version names the version and commit, crisp robots lists the shipped robots; and
# the dependencies are Debian 12 packages.
# Usage: test_deb_package.sh BUILD_DIR
set -euo pipefail
build=$1
expected_version=$("$build/bin/crisp" --version)  # the packaged binary is this one
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

(cd "$build" && cpack -G DEB -B "$work/out" > "$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; fail "cpack -G DEB"; }
runtime=$(find "$work/out" -maxdepth 1 -name 'crisp_*.deb' -print -quit)
development=$(find "$work/out" -maxdepth 1 -name 'libcrisp-dev_*.deb' -print -quit)
[[ -n $runtime && -n $development ]] || fail "expected crisp_*.deb and libcrisp-dev_*.deb, got: $(ls "$work/out")"

depends=$(dpkg-deb -f "$runtime" Depends)
echo "crisp Depends: $depends"
for package in libmujoco python3-numpy libc6 libstdc++6; do
  grep -q "$package" <<<"$depends" || fail "crisp.deb does not depend on $package: $depends"
done
dev_depends=$(dpkg-deb -f "$development" Depends)
for package in "crisp (= " libeigen3-dev liburdfdom-dev libmujoco-dev libceres-dev; do
  grep -qF "$package" <<<"$dev_depends" || fail "libcrisp-dev.deb does not depend on $package"
done

root=$work/root
dpkg-deb -x "$runtime" "$root"
dpkg-deb -x "$development" "$root"
[[ -x $root/usr/bin/crisp ]] || fail "no usr/bin/crisp in $runtime"
[[ -f $root/usr/share/crisp/robots/fr3/fr3.yaml ]] || fail "no robot data in $runtime"
[[ -f $root/usr/share/man/man1/crisp.1 ]] || fail "no man pages in $runtime"
[[ -f $root/usr/include/crisp/model/model.hpp ]] || fail "no headers in $development"
find "$root/usr/lib" -name crispConfig.cmake | grep -q . || fail "no CMake package in $development"

version=$("$root/usr/bin/crisp" --version)
[[ $version == "$expected_version" ]] || fail "crisp --version printed '$version', expected '$expected_version'"
robots=$("$root/usr/bin/crisp" robots)
echo "$robots"
for robot in fr3 panda iiwa14 gen3; do
  grep -q "^$robot " <<<"$robots" || fail "crisp robots from the package does not list $robot"
done
# The Python module sits where Debian's python3 looks under /usr.
[[ -f $root/usr/lib/python3/dist-packages/crisp/__init__.py ]] \
  || fail "no Python module in usr/lib/python3/dist-packages of $runtime"
python=${CRISP_TEST_PYTHON:-/usr/bin/python3}
if [[ -x $python ]]; then
  env ${CRISP_TEST_PYTHON_ENV:-} PYTHONPATH=$root/usr/lib/python3/dist-packages \
    "$python" -c "import crisp" \
    || fail "$python cannot import crisp from the package"
fi
echo "PASS: $(basename "$runtime") $(basename "$development")"
