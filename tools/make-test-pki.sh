#!/usr/bin/env bash
# make-test-pki.sh DIR RADAR...  — a test PKI for ssrbias over DDS Security
# (docs/design.md "DDS"). openssl only. For tests and trials: a site uses
# its own CA (docs/reference/dds.md "Security").
#
# Writes under DIR:
#   ca.pem, ca.key                      the test CA (ECDSA P-256), identity and permissions CA at once
#   governance.xml, governance.p7s     domain rules, S/MIME-signed by the CA
#   <role>.pem, <role>.key             each role's certificate (CN=<role>) and private key
#   <role>.permissions.xml / .p7s      its grant, S/MIME-signed by the CA
# for the roles
#   ssrbiasd          subscribes the inputs and control; the only publisher of
#                     corrected plots (and batches), estimates and status
#   frontend-<RADAR>  publishes ssr/plots/<RADAR> and ssr/plot_batches/<RADAR>
#                     only; reads its radar's estimate and the status
#   tracker           publishes tracker/tracks; reads corrected plots (and
#                     batches), estimates and status; publishes no output
#   replay            ssrbias-replay --dds and the benchmark client: publishes
#                     every radar's plots and batches, tracks and the only
#                     control topic; reads the outputs
#   bridge            ssrbias-asterix-bridge: a front-end of every RADAR given,
#                     of tracker/tracks and of ssr/adsb (CAT021); reads the
#                     outputs (for CAT063/048)
#   adsb-station      an ADS-B ground station: publishes ssr/adsb only; reads the status
#
# Options (environment):
#   SSRBIAS_PKI_PROTECTION=encrypt|sign  topic data and submessages ENCRYPT (default,
#                     AES-GCM), or submessages SIGN (GMAC over header and data:
#                     integrity and origin, no secrecy) with no second payload MAC
#   SSRBIAS_PKI_DAYS=N                   certificate validity from now (default 3650)
#   SSRBIAS_PKI_EXPIRED=ROLE[,ROLE]      these roles get a certificate that expired
#                     (valid 2020-01-01..2021-01-01), for the refusal tests
#   SSRBIAS_PKI_DOMAINS=MIN-MAX          DDS domain ids of the grants (default 0-232)
# The topic names are the config's defaults (ssr/plots/, ssr/plot_batches/,
# ssr/bias/, ssr/adsb, tracker/..., ssrbias/status, ssrbias/control): a site that renames
# topics edits the .xml and signs it again (docs/reference/dds.md "Security").
set -euo pipefail

usage() { echo "usage: $0 DIR RADAR..." >&2; exit 2; }
[ $# -ge 2 ] || usage
DIR=$1; shift
RADARS=("$@")
for r in "${RADARS[@]}"; do
  [[ "$r" =~ ^[A-Za-z0-9_.-]{1,64}$ ]] || { echo "$0: radar id \"$r\": must be 1 to 64 characters of A-Z a-z 0-9 _ - ." >&2; exit 2; }
done
PROTECTION=${SSRBIAS_PKI_PROTECTION:-encrypt}
# sign: every submessage (header and serialized data) carries a GMAC, so
# data are authenticated without a second, payload-level MAC. (data_protection
# SIGN as well fails in Debian's Fast DDS 2.9: every payload is refused at the
# reader, "EVP_DecryptFinal function returns an error", measured with
# tools/bench_security.py.)
case "$PROTECTION" in
  encrypt) KIND=ENCRYPT DATA_KIND=ENCRYPT ;;
  sign) KIND=SIGN DATA_KIND=NONE ;;
  *) echo "$0: SSRBIAS_PKI_PROTECTION=$PROTECTION: must be encrypt or sign" >&2; exit 2 ;;
esac
DAYS=${SSRBIAS_PKI_DAYS:-3650}
EXPIRED=",${SSRBIAS_PKI_EXPIRED:-},"
DOMAINS=${SSRBIAS_PKI_DOMAINS:-0-232}
DMIN=${DOMAINS%-*}
DMAX=${DOMAINS#*-}
ORG="ssrbias test PKI"

mkdir -p "$DIR"
cd "$DIR"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
q() { "$@" >"$WORK/log" 2>&1 || { cat "$WORK/log" >&2; exit 1; }; }

# ---- CA (openssl ca keeps a database: a throw-away one in $WORK) ----
mkdir -p "$WORK/ca/newcerts"
: >"$WORK/ca/index.txt"
echo 1000 >"$WORK/ca/serial"
cat >"$WORK/ca.cnf" <<EOF
[ ca ]
default_ca = test_ca
[ test_ca ]
dir = $WORK/ca
database = \$dir/index.txt
new_certs_dir = \$dir/newcerts
serial = \$dir/serial
default_md = sha256
policy = any
unique_subject = no
copy_extensions = none
x509_extensions = leaf
[ any ]
commonName = supplied
organizationName = optional
[ leaf ]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
[ req ]
distinguished_name = dn
[ dn ]
[ ca_ext ]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
EOF
q openssl ecparam -name prime256v1 -genkey -noout -out ca.key
q openssl req -x509 -new -key ca.key -sha256 -days "$((DAYS + 1))" -subj "/O=$ORG/CN=ssrbias test CA" \
  -config "$WORK/ca.cnf" -extensions ca_ext -out ca.pem
chmod 600 ca.key

# ---- governance ----
cat >governance.xml <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- ssrbias governance (tools/make-test-pki.sh, protection: $PROTECTION). Only authenticated
     participants join; discovery and liveliness are protected; every topic's readers and
     writers are checked against the permissions; submessages $KIND, topic data $DATA_KIND. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_domain_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>$DMIN</min><max>$DMAX</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>$KIND</discovery_protection_kind>
      <liveliness_protection_kind>$KIND</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$KIND</metadata_protection_kind>
          <data_protection_kind>$DATA_KIND</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
sign() {  # sign FILE.xml -> FILE.p7s (S/MIME, the form Fast DDS reads)
  q openssl smime -sign -in "$1.xml" -text -out "$1.p7s" -signer ca.pem -inkey ca.key
}
sign governance

# ---- roles ----
topics() {  # topics T... -> <topic> lines
  for t in "$@"; do printf '            <topic>%s</topic>\n' "$t"; done
}
permissions() {  # permissions ROLE "PUBLISH TOPICS" "SUBSCRIBE TOPICS"
  local role=$1 pub=$2 sub=$3 nb na subject
  # The grant names the certificate's subject as Fast DDS reads it: RFC 2253
  # (most significant RDN first), e.g. "O=ssrbias test PKI,CN=ssrbiasd".
  subject=$(openssl x509 -in "$role.pem" -noout -subject -nameopt RFC2253)
  subject=${subject#subject=}
  nb=$(date -u +%Y-%m-%dT%H:%M:%S)
  na=$(date -u -d "+$DAYS days" +%Y-%m-%dT%H:%M:%S)
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- ssrbias permissions of role $role (tools/make-test-pki.sh) -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$role">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$nb</not_before>
        <not_after>$na</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>$DMIN</min><max>$DMAX</max></id_range>
        </domains>
EOF
    if [ -n "$pub" ]; then
      printf '        <publish>\n          <topics>\n'
      # shellcheck disable=SC2086
      topics $pub
      printf '          </topics>\n        </publish>\n'
    fi
    if [ -n "$sub" ]; then
      printf '        <subscribe>\n          <topics>\n'
      # shellcheck disable=SC2086
      topics $sub
      printf '          </topics>\n        </subscribe>\n'
    fi
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$role.permissions.xml"
  sign "$role.permissions"
}
identity() {  # identity ROLE: key + certificate signed by the CA
  local role=$1
  q openssl ecparam -name prime256v1 -genkey -noout -out "$role.key"
  chmod 600 "$role.key"
  q openssl req -new -key "$role.key" -subj "/O=$ORG/CN=$role" -config "$WORK/ca.cnf" -out "$WORK/$role.csr"
  if [[ "$EXPIRED" == *",$role,"* ]]; then
    q openssl ca -batch -config "$WORK/ca.cnf" -cert ca.pem -keyfile ca.key -in "$WORK/$role.csr" \
      -startdate 20200101000000Z -enddate 20210101000000Z -notext -out "$role.pem"
  else
    q openssl ca -batch -config "$WORK/ca.cnf" -cert ca.pem -keyfile ca.key -in "$WORK/$role.csr" \
      -days "$DAYS" -notext -out "$role.pem"
  fi
}

ALL_PLOTS="" ALL_BATCHES="" ALL_BIAS=""
for r in "${RADARS[@]}"; do
  ALL_PLOTS+=" ssr/plots/$r"; ALL_BATCHES+=" ssr/plot_batches/$r"; ALL_BIAS+=" ssr/bias/$r"
done
OUTPUTS="tracker/corrected_plots tracker/corrected_plot_batches ssrbias/status$ALL_BIAS"

identity ssrbiasd
permissions ssrbiasd "$OUTPUTS" "$ALL_PLOTS $ALL_BATCHES tracker/tracks ssr/adsb ssrbias/control"
identity tracker
permissions tracker "tracker/tracks" "$OUTPUTS"
identity replay
permissions replay "$ALL_PLOTS $ALL_BATCHES tracker/tracks ssr/adsb ssrbias/control" "$OUTPUTS"
identity bridge
permissions bridge "$ALL_PLOTS $ALL_BATCHES tracker/tracks ssr/adsb" "$OUTPUTS"
identity adsb-station
permissions adsb-station "ssr/adsb" "ssrbias/status"
for r in "${RADARS[@]}"; do
  identity "frontend-$r"
  permissions "frontend-$r" "ssr/plots/$r ssr/plot_batches/$r" "ssr/bias/$r ssrbias/status"
done
echo "test PKI in $DIR: CA, governance ($PROTECTION), roles ssrbiasd tracker replay bridge adsb-station$(printf ' frontend-%s' "${RADARS[@]}")"
