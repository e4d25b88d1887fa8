#!/usr/bin/env bash
# Machines on one Linux host: network namespaces on one LAN, for the tests and benchmarks that
# need real network stacks between processes (docs/deployment.md, "Discovery"). Needs root and
# iproute2; blocking multicast needs nftables.
#
#   netns-lan.sh up PREFIX HOSTS [no-multicast]   namespaces PREFIX-h0 .. PREFIX-h<HOSTS-1>
#   netns-lan.sh down PREFIX                      kills what runs in them and deletes them
#
# Host i gets eth0 with 10.200.0.<i+1>/24 and loopback up; its veth's other end is a port of the
# bridge br0 in PREFIX-lan, the switch of the LAN. The addresses are the same for every LAN:
# each LAN is a network of its own, as two rooms' networks are. With no-multicast the switch
# drops every IPv4 multicast frame (224.0.0.0/4), as a network without multicast routing does:
# the hosts still send them. No default route: Fast DDS needs none.
set -euo pipefail

up() {
  local prefix=$1 hosts=$2 multicast=${3:-}
  local lan="$prefix-lan"
  ip netns add "$lan"
  ip -n "$lan" link add br0 type bridge
  ip -n "$lan" link set br0 up
  for ((i = 0; i < hosts; i++)); do
    local host="$prefix-h$i"
    ip netns add "$host"
    ip link add eth0 netns "$host" type veth peer name "port$i" netns "$lan"
    ip -n "$lan" link set "port$i" master br0 up
    ip -n "$host" addr add "10.200.0.$((i + 1))/24" dev eth0
    ip -n "$host" link set eth0 up
    ip -n "$host" link set lo up
  done
  if [ "$multicast" = no-multicast ]; then
    ip netns exec "$lan" nft -f - <<'NFT'
table bridge lan {
  chain forward {
    type filter hook forward priority 0;
    ip daddr 224.0.0.0/4 drop
  }
}
NFT
  elif [ -n "$multicast" ]; then
    echo "netns-lan.sh: unknown option \"$multicast\" (valid: no-multicast)" >&2
    return 2
  fi
}

down() {
  local prefix=$1
  for ns in $(ip netns list | awk '{print $1}' | grep -E "^$prefix-(lan|h[0-9]+)$" || true); do
    # What still runs inside would keep the namespace's network alive after its name is gone.
    ip netns pids "$ns" | xargs -r kill -9
    ip netns del "$ns"
  done
}

case "${1:-}" in
  up) [ $# -ge 3 ] || { echo "usage: $0 up PREFIX HOSTS [no-multicast]" >&2; exit 2; }
      up "$2" "$3" "${4:-}" ;;
  down) [ $# -eq 2 ] || { echo "usage: $0 down PREFIX" >&2; exit 2; }
        down "$2" ;;
  *) echo "usage: $0 up PREFIX HOSTS [no-multicast] | down PREFIX" >&2; exit 2 ;;
esac
