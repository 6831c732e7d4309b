#!/usr/bin/env bash
# Idl.CompilesWithIdlc: idl/vantage.idl must compile unchanged with another vendor's IDL 4
# compiler, Eclipse Cyclone DDS's idlc (Debian package cyclonedds-tools), in its default
# case-insensitive mode. fastddsgen is lenient where idlc is not (identifiers that differ
# only in case, e.g. `struct Bearing { double bearing; }`), so a file fastddsgen takes may
# still be refused by the DDS implementation a peer runs.
#
#   idlc_check.sh <idl file>
#
# Exit 0: idlc accepted the file (and wrote its C output). Exit 1: idlc refused it; its
# diagnostics are printed. Exit 77 (CTest SKIP_RETURN_CODE): no idlc on this machine
# ($IDLC, else `idlc` on PATH).
set -euo pipefail
idl="${1:?usage: idlc_check.sh <idl file>}"
[ -f "$idl" ] || { echo "idlc_check.sh: no such file: $idl"; exit 2; }
idlc="${IDLC:-$(command -v idlc || true)}"
if [ -z "$idlc" ] || [ ! -x "$idlc" ]; then
  echo "SKIPPED: idlc (Cyclone DDS IDL compiler) not found; install cyclonedds-tools (deploy/setup.sh does)"
  exit 77
fi
out="$(mktemp -d "${TMPDIR:-/tmp}/vantage-idlc.XXXXXX")"
trap 'rm -rf "$out"' EXIT
echo "$("$idlc" -v 2>&1 | head -n 1) on $idl"
status=0
"$idlc" -o "$out" "$idl" >"$out/idlc.log" 2>&1 || status=$?
cat "$out/idlc.log"
if [ "$status" -ne 0 ]; then
  echo "FAIL: idlc refused $(basename "$idl") (status $status); see its diagnostics above"
  exit 1
fi
stem="$(basename "$idl" .idl)"
for f in "$stem.h" "$stem.c"; do
  [ -s "$out/$f" ] || { echo "FAIL: idlc exited 0 but wrote no $f"; exit 1; }
done
echo "PASS: idlc accepted $(basename "$idl") and wrote $stem.h and $stem.c"
