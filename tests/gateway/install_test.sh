#!/usr/bin/env bash
# The deployment install rules (gateway/install_deployment.cmake): with prefix /usr the
# unit is installed unchanged and the configuration lands in /etc; another prefix rewrites the
# unit's paths; an existing configuration is never overwritten.
set -euo pipefail
install_script=$1   # <build>/gateway/cmake_install.cmake
source_unit=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

(cd "$work" && DESTDIR="$work/a" cmake -DCMAKE_INSTALL_PREFIX=/usr -P "$install_script" >/dev/null)
cmp -s "$work/a/usr/lib/systemd/system/compass-gateway.service" "$source_unit" \
  || fail "with prefix /usr the unit must be installed unchanged"
[ -f "$work/a/usr/share/compass-gateway/compass-gateway.example.toml" ] || fail "example not installed"
[ -f "$work/a/etc/compass-gateway/compass-gateway.toml" ] || fail "live config not in /etc"
[ -z "$(ls -A "$work" | grep -v '^a$')" ] || fail "the install wrote outside DESTDIR: $(ls "$work")"

echo "# edited by the administrator" >> "$work/a/etc/compass-gateway/compass-gateway.toml"
(cd "$work" && DESTDIR="$work/a" cmake -DCMAKE_INSTALL_PREFIX=/usr -P "$install_script" >/dev/null)
tail -n 1 "$work/a/etc/compass-gateway/compass-gateway.toml" | grep -q 'edited by the administrator' \
  || fail "a reinstall overwrote the live configuration"

(cd "$work" && DESTDIR="$work/b" cmake -DCMAKE_INSTALL_PREFIX=/opt/cgw -P "$install_script" >/dev/null)
grep -qx 'ExecStart=/opt/cgw/bin/compass-gateway --config /etc/opt/cgw/compass-gateway/compass-gateway.toml' \
  "$work/b/opt/cgw/lib/systemd/system/compass-gateway.service" || fail "unit paths not rewritten for /opt/cgw"
[ -f "$work/b/etc/opt/cgw/compass-gateway/compass-gateway.toml" ] || fail "config not in /etc/opt/cgw"
echo "install rules: ok"
