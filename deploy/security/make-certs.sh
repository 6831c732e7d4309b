#!/usr/bin/env bash
# Makes the DDS Security material of a Vantage run with openssl: a certificate authority,
# one identity (key + certificate) per process, a governance document and one permissions
# document per process, both signed by the CA (S/MIME, as DDS Security requires).
#
#   deploy/security/make-certs.sh --out DIR [--mode centralised|decentralised] ROBOT_ID...
#
# e.g.  deploy/security/make-certs.sh --out build/security r1 r2
#
# Idempotent: an existing CA and existing identities are kept (so certificates already
# copied to robots stay valid); identities of new robots are added; the governance and
# permissions documents are rewritten and re-signed only when their content changes. When
# the last run had the same mode and robots and every file is there, it does nothing
# (a few milliseconds, no openssl).
#
# Layout of DIR (see deploy/README.md, "Security"):
#   ca.key ca.pem                 the CA (keep ca.key off the robots)
#   governance.xml governance.p7s the domain rules, signed
#   <identity>.key <identity>.pem <identity>.permissions.xml <identity>.permissions.p7s
# with identities "world", "planner" and "agent.<robot id>".
#
# Least privilege, per role (docs/protocol.md, "Security"): only the world publishes
# clock and truth; each agent publishes its own robot's description, observations and done
# (vantage/<topic>/<robot id>) and reads only its own plans; only the planner publishes
# plans and targets, except in decentralised mode where every agent plans and fuses for
# itself and so publishes its own plans and targets (and reads every robot's observations);
# in coordinated mode each agent also reads its own proposal topic (the negotiation handed to
# it) and publishes to every other robot's.
set -euo pipefail

usage() { sed -n '2,/^set /{/^#/p}' "$0" | sed 's/^# \{0,1\}//'; exit 2; }

out="" mode=centralised robots=()
while (($#)); do
  case "$1" in
    --out) out="${2:?--out needs a directory}"; shift 2 ;;
    --mode) mode="${2:?--mode needs centralised, decentralised or coordinated}"; shift 2 ;;
    -h|--help) usage ;;
    -*) echo "make-certs: unknown option '$1'" >&2; exit 2 ;;
    *) robots+=("$1"); shift ;;
  esac
done
[ -n "$out" ] || { echo "make-certs: --out DIR is required" >&2; exit 2; }
[ "$mode" = centralised ] || [ "$mode" = decentralised ] || [ "$mode" = coordinated ] ||
  { echo "make-certs: --mode: expected centralised, decentralised or coordinated, got '$mode'" >&2; exit 2; }
((${#robots[@]})) || { echo "make-certs: name at least one robot id" >&2; exit 2; }
for r in "${robots[@]}"; do
  # Subjects are compared as RFC 2253 strings: keep ids to characters that need no escaping.
  [[ "$r" =~ ^[A-Za-z0-9._-]{1,64}$ ]] ||
    { echo "make-certs: robot id '$r': secure runs need ids of 1-64 characters A-Z a-z 0-9 . _ -" >&2; exit 2; }
done
command -v openssl >/dev/null || { echo "make-certs: openssl not found (deploy/setup.sh installs it)" >&2; exit 1; }

mkdir -p "$out"
chmod 700 "$out"
cd "$out"
days=3650

# Fast path (vantage run --secure calls this before every run): nothing to do when the last
# complete run had the same mode and robots and every file it made is still there.
# permissions=2: the planner reads targets/* (docs/protocol.md, "Planner failover"); older
# directories are made anew.
inputs="mode=$mode robots=${robots[*]} permissions=2"
expected=(ca.key ca.pem governance.xml governance.p7s)
for name in world planner "${robots[@]/#/agent.}"; do
  expected+=("$name.key" "$name.pem" "$name.permissions.xml" "$name.permissions.p7s")
done
up_to_date() {
  [ -s .made-for ] && [ "$(cat .made-for)" = "$inputs" ] || return 1
  local f
  for f in "${expected[@]}"; do [ -s "$f" ] || return 1; done
}
if up_to_date; then
  echo "make-certs: $out up to date ($mode; identities: world planner ${robots[*]/#/agent.})"
  exit 0
fi
rm -f .made-for

# --- CA -------------------------------------------------------------------------------
if [ ! -s ca.key ] || [ ! -s ca.pem ]; then
  openssl ecparam -name prime256v1 -genkey -noout -out ca.key 2>/dev/null
  openssl req -x509 -new -key ca.key -sha256 -days "$days" -subj "/O=Vantage/CN=Vantage CA" \
    -out ca.pem 2>/dev/null
  chmod 600 ca.key
  echo "make-certs: made the CA ($out/ca.pem)"
fi

# --- identities -------------------------------------------------------------------------
identity() {  # name
  local name=$1
  if [ -s "$name.key" ] && [ -s "$name.pem" ] && openssl verify -CAfile ca.pem "$name.pem" >/dev/null 2>&1; then
    return
  fi
  openssl ecparam -name prime256v1 -genkey -noout -out "$name.key" 2>/dev/null
  chmod 600 "$name.key"
  openssl req -new -key "$name.key" -subj "/O=Vantage/CN=$name" -out "$name.csr" 2>/dev/null
  openssl x509 -req -in "$name.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -sha256 -days "$days" \
    -out "$name.pem" 2>/dev/null
  rm -f "$name.csr"
  echo "make-certs: made identity $name"
}

subject() {  # the certificate subject as the permissions document must name it
  openssl x509 -noout -subject -nameopt RFC2253 -in "$1.pem" | sed 's/^subject=//'
}

# Writes $1 from stdin and signs it into $2 when the content changed (or $2 is missing).
sign_if_changed() {
  local doc=$1 signed=$2 tmp
  tmp=$(mktemp)
  cat >"$tmp"
  if [ -s "$doc" ] && cmp -s "$tmp" "$doc" && [ -s "$signed" ]; then rm -f "$tmp"; return; fi
  mv "$tmp" "$doc"
  chmod 644 "$doc"
  openssl smime -sign -in "$doc" -text -out "$signed" -signer ca.pem -inkey ca.key
}

cert_date() {  # identity, -startdate|-enddate -> 2026-12-14T21:27:27 (UTC)
  date -u -d "$(openssl x509 -noout "$2" -in "$1.pem" | sed 's/^[^=]*=//')" +%Y-%m-%dT%H:%M:%S
}

topics() {  # XML <topic> list
  local t
  for t in "$@"; do printf '              <topic>vantage/%s</topic>\n' "$t"; done
}

rule() {  # publish|subscribe topic...
  local kind=$1; shift
  (($#)) || return 0
  printf '          <%s>\n            <topics>\n' "$kind"
  topics "$@"
  printf '            </topics>\n            <partitions><partition>*</partition></partitions>\n          </%s>\n' "$kind"
}

permissions() {  # identity, publish list, subscribe list (space separated)
  local name=$1 pub=$2 sub=$3 not_before not_after
  # The grant is valid exactly as long as the identity's certificate, so that re-running
  # this script on unchanged inputs rewrites nothing.
  not_before=$(cert_date "$name" -startdate)
  not_after=$(cert_date "$name" -enddate)
  # shellcheck disable=SC2086
  sign_if_changed "$name.permissions.xml" "$name.permissions.p7s" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$(subject "$name")</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
$(rule publish $pub)
$(rule subscribe $sub)
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

identity world
identity planner
for r in "${robots[@]}"; do identity "agent.$r"; done

# Governance: nobody unauthenticated, access control on join, everything encrypted.
sign_if_changed governance.xml governance.p7s <<'EOF'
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
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF

set -f  # the topic lists below hold "*" patterns, never file globs
# Topics are per sender (docs/protocol.md, "Security"): vantage/observations/r1 is r1's, so
# a grant of only its own topics binds every sample an agent writes to its identity.
per() {  # topic robot... -> topic/robot...
  local t=$1 r; shift
  for r in "$@"; do printf '%s/%s ' "$t" "$r"; done
}
world_pub="clock truth"
world_sub="robot_description/* observations/* plan/* targets/* done/*"
if [ "$mode" = centralised ]; then
  planner_pub="plan/* targets/planner"
else
  planner_pub=""  # no planner runs; it may still read, for monitoring
fi
planner_sub="clock observations/* targets/*"  # targets: a restarted planner starts from the agents' state
permissions world "$world_pub" "$world_sub"
permissions planner "$planner_pub" "$planner_sub"
for r in "${robots[@]}"; do
  # Its own plans and fused state in both modes: decentralised always, centralised when the
  # planner is lost (planner failover, docs/protocol.md); every robot's bearings and the
  # planner's fused state, for its own fusion.
  agent_pub="$(per robot_description "$r")$(per observations "$r")$(per done "$r")$(per plan "$r")$(per targets "$r")"
  agent_sub="clock truth $(per plan "$r")observations/* targets/*"
  if [ "$mode" = coordinated ]; then  # the negotiation's turns (docs/protocol.md, "Coordinated")
    agent_pub="$agent_pub proposal/*"
    agent_sub="$agent_sub $(per proposal "$r")"
  fi
  permissions "agent.$r" "$agent_pub" "$agent_sub"
done
echo "$inputs" >.made-for
echo "make-certs: $out ready ($mode; identities: world planner ${robots[*]/#/agent.})"
