#!/usr/bin/env bash
# netns_lockstep_test.sh with DDS-Security: a PKI made here by
# deploy/security/make_pki.sh (in a temp folder, removed on exit), every
# process of the four-host run started with --secure; trajectory.csv must
# still equal ugv_sim's byte for byte. Skips (77) as the plain test does.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
(( EUID == 0 )) || { echo "SKIPPED: needs root to create network namespaces (running as uid $EUID)" >&2; exit 77; }
pki_root=$(mktemp -d /tmp/ugv_netns_pki.XXXXXX)
trap 'rm -rf "$pki_root"' EXIT
bash "$here/../../deploy/security/make_pki.sh" "$pki_root/pki" >/dev/null
rc=0
bash "$here/netns_lockstep_test.sh" --secure "$pki_root/pki" | tee "$pki_root/out.log" || rc=$?
(( rc == 0 )) || exit "$rc"
grep -q "dds.secure: true" "$pki_root/out.log" || { echo "FAILED: the run was not secure (dds.secure)" >&2; exit 1; }
