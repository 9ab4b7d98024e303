#!/usr/bin/env bash
# The shipped unit passes `systemd-analyze verify` (syntax, known directives, sane values) and
# keeps the hardening the deployment docs promise. verify insists that ExecStart names an
# existing executable, so it checks a copy that points at /bin/true; everything else is as
# shipped. --man=no: verify would look for the Documentation= page, which the package installs
# and the build machine does not have.
set -euo pipefail
analyze=$1
unit=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

grep -q '^ExecStart=/usr/bin/compass-gateway --config /etc/compass-gateway/compass-gateway.toml$' "$unit" \
  || { echo "FAIL: ExecStart is not the documented command line" >&2; exit 1; }
for directive in User=compass-gateway Group=compass-gateway NoNewPrivileges=yes ProtectSystem=strict \
                 StateDirectory=compass-gateway SupplementaryGroups=dialout \
                 'RestrictAddressFamilies=AF_CAN AF_UNIX AF_NETLINK' CapabilityBoundingSet= \
                 ProtectHome=yes PrivateTmp=yes RestartPreventExitStatus=2; do
  grep -qx "$directive" "$unit" || { echo "FAIL: $directive missing" >&2; exit 1; }
done

sed 's#^ExecStart=/usr/bin/compass-gateway#ExecStart=/bin/true#' "$unit" > "$work/compass-gateway.service"
if ! out=$("$analyze" verify --man=no "$work/compass-gateway.service" 2>&1); then
  echo "FAIL: systemd-analyze verify:" >&2
  echo "$out" >&2
  exit 1
fi
if [ -n "$out" ]; then
  echo "FAIL: systemd-analyze verify warns:" >&2
  echo "$out" >&2
  exit 1
fi
exposure=$("$analyze" security --offline=true "$work/compass-gateway.service" 2>/dev/null \
           | sed -n 's/.*Overall exposure level for compass-gateway.service: \([0-9.]*\).*/\1/p')
echo "systemd-analyze verify: clean; security exposure: ${exposure:-n/a}"
if [ -n "$exposure" ] && awk -v e="$exposure" 'BEGIN { exit !(e > 2.0) }'; then
  echo "FAIL: exposure $exposure above 2.0" >&2
  exit 1
fi
