#!/usr/bin/env bash
# Makes the DDS-Security files of the fcs node set with openssl (docs/security.md):
# a CA, one identity per node, a signed governance file and signed per-node
# permissions (least privilege), plus the intruder set the tests use. The grants
# come from the node-set files (what each node declares it publishes and
# subscribes): `fcs_launch security` writes them, this script signs them.
#
#   launch_scripts/make_security.sh [--build DIR] [--set FILE|NAME ...] DIR
#
# See usage() below. It refuses to touch an existing non-empty DIR (keys are
# never overwritten); it builds everything in a temporary directory next to DIR
# and renames it to DIR only once all files are made, so a failure leaves no
# half-made set behind.
set -euo pipefail
prog=make_security.sh

usage() {
  cat <<'EOF'
usage: launch_scripts/make_security.sh [--build DIR] [--set FILE|NAME ...] DIR

  --build DIR   the build holding nodes/fcs_launch, which writes the grants
                (default build, relative to the repository)
  --set SET     the node sets whose nodes get identities and grants (repeat it);
                default every file of config/nodesets/ (tools.yaml declares the
                tools: fcs_echo, fcs_topics, fcs_top, fcs_bridge, fcs_fault, fcs_intruder)

Creates DIR (which must not exist, or be empty) holding:

  ca_cert.pem                 the CA certificate (EC P-256): identity CA and permissions CA
  private/ca_key.pem          the CA's private key (signs identities, governance, permissions;
                              keep it off the machines that fly)
  governance.xml, .smime      domain rules, the .smime signed by the CA (what the nodes load)
  NODE/cert.pem, NODE/key.pem         NODE's identity, signed by the CA
  NODE/permissions.xml, .smime        what NODE may publish and subscribe to, signed by the CA:
     for each node of the sets, what it declares (publishes, subscribes) plus fcs/health
     (every fcs node reports there; the sensor source reads it), and NODE_standby for the
     controller and the EKF (hot standbys). By default: every node of the shipped sets
     (config/nodesets/*.yaml), their standbys, and the tools of config/nodesets/tools.yaml:
     fcs_echo fcs_topics fcs_top fcs_bridge fcs_fault, fcs_launch (the launcher reads fcs/health), and
     fcs_intruder (a valid identity that may only subscribe to fcs/health: for the tests)
  other_ca/                   a second, unrelated CA with its own governance and an
                              identity other_ca/fcs_intruder allowed everything
                              (a certificate the node set must refuse: for the tests)

A node started with --secure DIR loads DIR/ca_cert.pem, DIR/governance.smime
and DIR/<its name>/{cert.pem,key.pem,permissions.smime}.

Exit codes: 0 done, 1 openssl failed, 2 bad arguments, a bad set file, no fcs_launch
in the build, or DIR exists and is not empty.
EOF
}

usage_error() {
  printf '%s: %s\n' "$prog" "$1" >&2
  printf "(run '%s --help' for the usage)\n" "$prog" >&2
  exit 2
}

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(dirname "$here")
build=build
sets=() args=()
while (($#)); do
  case $1 in
    -h | --help)
      usage
      exit 0
      ;;
    --build | --set)
      (($# >= 2)) || usage_error "$1 needs a value"
      if [[ $1 == --build ]]; then build=$2; else sets+=("$2"); fi
      shift 2
      ;;
    --build=*) build=${1#*=} && shift ;;
    --set=*) sets+=("${1#*=}") && shift ;;
    -*) usage_error "unknown option '$1' (allowed: --build --set --help)" ;;
    *) args+=("$1") && shift ;;
  esac
done
((${#args[@]} > 0)) || usage_error "missing DIR, the directory to create"
((${#args[@]} == 1)) || usage_error "takes one argument, DIR (got ${#args[@]})"
set -- "${args[0]}"
[[ $build == /* ]] || build=$repo/$build
launcher=$build/nodes/fcs_launch
if [[ ! -x $launcher ]]; then
  printf '%s: %s not found: it writes the grants from the node-set files\n' "$prog" "$launcher" >&2
  printf 'build it (launch_scripts/build.sh, or cmake --build build --target fcs_launch), or give --build DIR\n' >&2
  exit 2
fi
if ((${#sets[@]} == 0)); then sets=("$repo"/config/nodesets/*.yaml); fi
command -v openssl >/dev/null || {
  printf '%s: openssl not found (launch_scripts/install_deps.sh installs it)\n' "$prog" >&2
  exit 1
}
dest=$1
if [[ -e $dest ]]; then
  [[ -d $dest ]] || usage_error "'$dest' exists and is not a directory"
  [[ -z $(ls -A -- "$dest") ]] || usage_error "'$dest' is not empty: refusing to overwrite keys (remove it or pick another DIR)"
fi
dest=$(realpath -m -- "$dest")
mkdir -p "$(dirname "$dest")" || usage_error "cannot create the parent of '$dest'"
work=$(mktemp -d "$(dirname "$dest")/.make_security.XXXXXX")
trap 'rm -rf "$work"' EXIT

# ------------------------------------------------------------- topics and grants
T_CLOCK=fcs/clock T_TRUTH=fcs/plant/truth T_CLEAN=fcs/sensors/clean T_MEAS=fcs/sensors/measured
T_EST=fcs/estimate T_REF=fcs/reference T_CMD=fcs/actuators/command T_STATUS=fcs/controller/status
T_HEALTH=fcs/health T_FAULTS=fcs/noise/faults
ALL_TOPICS="$T_CLOCK $T_TRUTH $T_CLEAN $T_MEAS $T_EST $T_REF $T_CMD $T_STATUS $T_HEALTH $T_FAULTS"

# The grants are not here: fcs_launch security writes them from the node-set files
# (nodes/launch/security.hpp). ALL_TOPICS is for the governance's topic rules and the
# other CA's intruder, who may do anything.

DAYS=3650
# Grants are valid from a day ago (clock skew between hosts) to the certificates' end.
not_before=$(date -u -d '1 day ago' +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "$DAYS days" +%Y-%m-%dT%H:%M:%S)

ossl() {  # openssl, quiet unless it fails
  local out
  if ! out=$(openssl "$@" 2>&1); then
    printf '%s: openssl %s failed:\n%s\n' "$prog" "$1" "$out" >&2
    exit 1
  fi
}

# make_ca DIR CN: DIR/ca_cert.pem, DIR/private/ca_key.pem. The CA also signs the
# governance and permissions documents itself (S/MIME, the CA as signer), so its
# keyUsage needs digitalSignature: without it OpenSSL's PKCS7_verify refuses the
# signer ("unsuitable certificate purpose") and Fast DDS fails to create the
# participant without saying why.
make_ca() {
  mkdir -p "$1/private"
  chmod 700 "$1/private"
  ossl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$1/private/ca_key.pem"
  ossl req -x509 -new -key "$1/private/ca_key.pem" -sha256 -days "$DAYS" -subj "/O=fcs/CN=$2" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -out "$1/ca_cert.pem"
}

# make_identity CADIR NAME: CADIR/NAME/{key.pem,cert.pem} signed by CADIR's CA
make_identity() {
  local ca=$1 d=$1/$2
  mkdir -p "$d"
  ossl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$d/key.pem"
  chmod 600 "$d/key.pem"
  ossl req -new -key "$d/key.pem" -subj "/O=fcs/CN=$2" -out "$d/cert.csr"
  printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$d/ext.cnf"
  ossl x509 -req -in "$d/cert.csr" -CA "$ca/ca_cert.pem" -CAkey "$ca/private/ca_key.pem" \
    -set_serial "0x$(openssl rand -hex 8)" -days "$DAYS" -sha256 -extfile "$d/ext.cnf" -out "$d/cert.pem"
  rm -f "$d/cert.csr" "$d/ext.cnf"
}

# sign CADIR FILE.xml: FILE.smime, S/MIME (text) signed by CADIR's CA, as Fast DDS reads it
# (then verified as Fast DDS will: a file it would refuse fails here, with OpenSSL's reason)
sign() {
  ossl smime -sign -text -in "$2" -out "${2%.xml}.smime" -signer "$1/ca_cert.pem" -inkey "$1/private/ca_key.pem"
  ossl smime -verify -text -in "${2%.xml}.smime" -CAfile "$1/ca_cert.pem" -out /dev/null
}

topic_rule() {  # topic_rule EXPRESSION: access control on, everything encrypted
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
EOF
}

# governance CADIR: every domain; unauthenticated participants refused, joining
# needs permissions, discovery, liveliness and whole RTPS messages encrypted; one
# rule per fcs topic, then a catch-all: any other topic needs a permission nobody has.
governance() {
  {
    cat <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
EOF
    local t
    for t in $ALL_TOPICS '*'; do topic_rule "$t"; done
    cat <<'EOF'
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  } >"$1/governance.xml"
  sign "$1" "$1/governance.xml"
}

topics_xml() {  # topics_xml KIND "T1 T2 ...": <publish>/<subscribe> block (nothing when empty)
  [[ -n $2 ]] || return 0
  local t
  printf '        <%s>\n          <topics>\n' "$1"
  for t in $2; do printf '            <topic>%s</topic>\n' "$t"; done
  printf '          </topics>\n        </%s>\n' "$1"
}

# permissions CADIR NAME PUB SUB: CADIR/NAME/permissions.{xml,smime}; default DENY (the format
# fcs_launch security writes: only the other CA's intruder is made here)
permissions() {
  local d=$1/$2 subject
  subject=$(openssl x509 -in "$d/cert.pem" -noout -subject -nameopt RFC2253)
  subject=${subject#subject=}
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$2">
      <subject_name>$subject</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
EOF
    topics_xml publish "$3"
    topics_xml subscribe "$4"
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$d/permissions.xml"
  sign "$1" "$d/permissions.xml"
}

# ------------------------------------------------------------- the real set
make_ca "$work" "fcs CA"
governance "$work"
# The grants, from the sets: $work/grants/NAME/permissions.xml, subject CN=NAME,O=fcs
set_args=()
for s in "${sets[@]}"; do set_args+=(--set "$s"); done
rc=0
"$launcher" security "$work/grants" --config "$repo/config" "${set_args[@]}" \
  --not-before "$not_before" --not-after "$not_after" >/dev/null || rc=$?
if ((rc != 0)); then
  printf '%s: fcs_launch security failed (exit %d): no grants\n' "$prog" "$rc" >&2
  exit $((rc == 2 ? 2 : 1))
fi
for g in "$work"/grants/*/permissions.xml; do
  n=$(basename "$(dirname "$g")")
  [[ ! -e $work/$n ]] || usage_error "a node named '$n' would overwrite $n/ of the security directory: rename it"
  make_identity "$work" "$n"
  subject=$(openssl x509 -in "$work/$n/cert.pem" -noout -subject -nameopt RFC2253)
  subject=${subject#subject=}
  if ! grep -qF "<subject_name>$subject</subject_name>" "$g"; then
    printf '%s: the grant of %s does not name its certificate'"'"'s subject %s\n' "$prog" "$n" "$subject" >&2
    exit 1
  fi
  mv -- "$g" "$work/$n/permissions.xml"
  sign "$work" "$work/$n/permissions.xml"
done
rm -rf -- "$work/grants"

# ------------------------------------------------------------- another CA (tests)
# A complete foreign deployment: its own CA, governance and an fcs_intruder that
# its CA lets do anything. Its certificate does not chain to the real CA.
make_ca "$work/other_ca" "other CA"
governance "$work/other_ca"
make_identity "$work/other_ca" fcs_intruder
permissions "$work/other_ca" fcs_intruder "$ALL_TOPICS" "$ALL_TOPICS"

chmod 755 "$work"
if [[ -d $dest ]]; then rmdir -- "$dest"; fi
mv -T -- "$work" "$dest"
trap - EXIT
printf '%s: DDS-Security files in %s (CA key: %s/private/ca_key.pem)\n' "$prog" "$dest" "$dest"
