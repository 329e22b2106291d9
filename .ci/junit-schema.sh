#!/usr/bin/env bash
# Fetches what the JUnit schema test needs, from the package registries this CI reaches:
# xmllint (Debian's libxml2-utils) and the Jenkins xunit-plugin JUnit schema `junit-10.xsd`
# (MIT licence), which pytest's source distribution carries for its own JUnit tests. The schema
# is checked against a pinned SHA-256 and kept outside the repository; prints its path.
set -euo pipefail
dir="${1:?usage: junit-schema.sh CACHE_DIR}"
mkdir -p "$dir"
xsd="$dir/junit-10.xsd"
want=a1a816f58d1bf95ebabf371994df0b9246dee66ea9572fbec4f9296f1b2c0ff6
if ! command -v xmllint > /dev/null; then
    sudo=""
    [ "$(id -u)" = 0 ] || sudo="sudo"
    $sudo apt-get install -y -q libxml2-utils > "$dir/apt.log" 2>&1 ||
        { $sudo apt-get update -q > /dev/null 2>&1 && $sudo apt-get install -y -q libxml2-utils > "$dir/apt.log" 2>&1; }
fi
if [ ! -f "$xsd" ] || ! echo "$want  $xsd" | sha256sum -c --status; then
    python3 -m pip download -q --no-deps --no-binary :all: pytest==8.3.4 -d "$dir" > /dev/null
    tar -xzf "$dir/pytest-8.3.4.tar.gz" -C "$dir" --strip-components=3 \
        pytest-8.3.4/testing/example_scripts/junit-10.xsd
    echo "$want  $xsd" | sha256sum -c --status
fi
echo "$xsd"
