#!/usr/bin/env bash
# Creates the DDS-Security material of secure runs (--secure DIR) in DIR:
#
#   deploy/security/make_pki.sh DIR [--force] [--days N]
#
#   DIR/ca.pem, DIR/ca.key          the run's CA (identity CA and permissions CA);
#                                   keep ca.key offline, no process reads it
#   DIR/governance.p7s              signed governance (governance.xml in clear)
#   DIR/<role>/cert.pem, key.pem    one identity per role: sensor, channel,
#                                   controller, actuator, monitor (read-only)
#   DIR/<role>/permissions.p7s      signed permissions (permissions.xml in clear):
#                                   exactly the topics the role writes and reads
#
# Governance: unauthenticated participants refused, join access control on,
# read and write access control on every topic; discovery, liveliness and
# each payload (data) encrypted with AES-GCM, on every domain 0..232.
# Submessage (metadata) protection stays off: Fast DDS 2.9 derives fresh
# session keys (HMAC-SHA256) for every protected submessage it receives,
# most of what security costs a process in CPU: with it a lock-step slot cost
# 2.2 x the plain CPU (1.5 x without), and the secure rate fell below half
# the plain one when the plain runs were fastest; without it an outsider
# holding no key can forge or replay RTPS heartbeats, acknowledgements and
# sequence numbers (a denial of service: a replayed payload is refused by the
# packet checks), but can neither read nor alter a payload
# (docs/distributed.md, "Secure runs"). Whole-message RTPS protection stays
# off too: it costs more still, and Fast DDS 2.9 aborts with it when a
# discovery server is involved.
# Keys are ECDSA P-256; certificates are valid for --days (default 365).
# An existing DIR with keys is never overwritten (exit 2) unless --force.
# Exit: 0 done, 1 openssl failed, 2 usage error or keys already there.
set -euo pipefail

usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//' >&2; exit 2; }
dir=""
force=0
days=365
while [[ $# -gt 0 ]]; do
  case $1 in
    --force) force=1; shift ;;
    --days) [[ $# -ge 2 && $2 =~ ^[1-9][0-9]*$ ]] || usage; days=$2; shift 2 ;;
    -h|--help) usage ;;
    -*) echo "make_pki.sh: unknown option '$1'" >&2; usage ;;
    *) [[ -z $dir ]] || usage; dir=$1; shift ;;
  esac
done
[[ -n $dir ]] || usage
command -v openssl >/dev/null || { echo "make_pki.sh: no openssl command (apt-get install openssl)" >&2; exit 1; }

roles=(sensor channel controller actuator monitor)
existing=$(find "$dir" -name '*.key' -o -name 'key.pem' 2>/dev/null | head -n 1 || true)
if [[ -n $existing && $force -eq 0 ]]; then
  echo "make_pki.sh: '$dir' already holds keys ($existing); refusing to overwrite them (use --force to replace the whole PKI)" >&2
  exit 2
fi

# Topics: common/dds/topics.hpp (data and telemetry) and node/peers.cpp (one
# status topic per identity, so that only the holder of a role's certificate
# can claim it). Each role writes its own telemetry topic; only the monitor
# reads them.
status_topic() { echo "ugv/peer_status/$1"; }
publishes() {
  case $1 in
    sensor) echo "ugv/sensor_packets ugv/telemetry/plant" ;;
    channel) echo "ugv/sensor_frames ugv/control_frames ugv/telemetry/links" ;;
    controller) echo "ugv/control_packets ugv/telemetry/controller" ;;
    actuator) echo "ugv/applied_inputs ugv/telemetry/actuator" ;;
    monitor) echo "" ;;
  esac
}
subscribes() {
  case $1 in
    sensor) echo "ugv/applied_inputs" ;;
    channel) echo "ugv/sensor_packets ugv/control_packets" ;;
    controller) echo "ugv/sensor_frames" ;;
    actuator) echo "ugv/control_frames" ;;
    monitor) echo "ugv/sensor_packets ugv/sensor_frames ugv/control_packets ugv/control_frames ugv/applied_inputs" \
                  "ugv/telemetry/plant ugv/telemetry/controller ugv/telemetry/links ugv/telemetry/actuator" ;;
  esac
}
all_status_topics() {
  local r
  for r in sensor channel controller actuator; do status_topic "$r"; done
}

umask 077
mkdir -p "$dir"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
log=$tmp/openssl.log
ossl() { openssl "$@" 2>>"$log" || { echo "make_pki.sh: openssl $1 failed:" >&2; cat "$log" >&2; exit 1; }; }

ossl ecparam -name prime256v1 -genkey -noout -out "$dir/ca.key"
ossl req -x509 -new -key "$dir/ca.key" -sha256 -days "$days" -subj "/C=XX/O=UGV testbed/CN=UGV run CA" \
  -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" -out "$dir/ca.pem"

sign() {  # sign IN.xml OUT.p7s: S/MIME, clear text, signed by the CA
  ossl smime -sign -in "$1" -text -out "$2" -signer "$dir/ca.pem" -inkey "$dir/ca.key"
}

cat >"$dir/governance.xml" <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="omg_shared_ca_domain_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>NONE</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
sign "$dir/governance.xml" "$dir/governance.p7s"

topics_xml() {  # topics_xml KIND TOPIC...: a <publish>/<subscribe> block, nothing if no topic
  local kind=$1 t
  shift
  (($#)) || return 0
  echo "        <$kind>"
  echo "          <topics>"
  for t in "$@"; do echo "            <topic>$t</topic>"; done
  echo "          </topics>"
  echo "        </$kind>"
}

not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
serial=1
for role in "${roles[@]}"; do
  mkdir -p "$dir/$role"
  ossl ecparam -name prime256v1 -genkey -noout -out "$dir/$role/key.pem"
  ossl req -new -key "$dir/$role/key.pem" -subj "/C=XX/O=UGV testbed/CN=ugv $role" -out "$tmp/$role.csr"
  ossl x509 -req -in "$tmp/$role.csr" -CA "$dir/ca.pem" -CAkey "$dir/ca.key" -set_serial "$((serial++))" \
    -sha256 -days "$days" -out "$dir/$role/cert.pem"
  # Fast DDS matches the grant to the certificate by its RFC 2253 subject.
  subject=$(openssl x509 -in "$dir/$role/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  writes=()
  [[ $role == monitor ]] || writes=("$(status_topic "$role")")
  read -r -a data_writes <<<"$(publishes "$role")"
  read -r -a data_reads <<<"$(subscribes "$role")"
  mapfile -t status_reads < <(all_status_topics)
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="ugv_$role">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>0</min><max>232</max></id_range>
        </domains>
EOF
    topics_xml publish "${writes[@]}" "${data_writes[@]}"
    topics_xml subscribe "${status_reads[@]}" "${data_reads[@]}"
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$dir/$role/permissions.xml"
  sign "$dir/$role/permissions.xml" "$dir/$role/permissions.p7s"
done
chmod 644 "$dir"/*.pem "$dir"/*.xml "$dir"/*.p7s "$dir"/*/cert.pem "$dir"/*/permissions.*
chmod 755 "$dir" "$dir"/*/
echo "make_pki.sh: CA, governance and identities of ${roles[*]} in $dir (ca.key signs; keep it offline)"
