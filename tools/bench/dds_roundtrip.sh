#!/usr/bin/env bash
# Round-trip latency of herding_dds (VelocityCommand, 20-robot WorldState) next to ddsperf's
# ping/pong, in the same invocation and with the same loopback-only configuration.
# Usage: tools/bench/dds_roundtrip.sh [SECONDS_FOR_DDSPERF] [COUNT]
set -euo pipefail
top="$(cd "$(dirname "$0")/../.." && pwd)"
secs=${1:-10}
count=${2:-20000}
bench="$top/install/herding_msgs/lib/herding_msgs/bench_roundtrip"
[ -x "$bench" ] || { echo "build first: colcon build --packages-up-to herding_msgs" >&2; exit 1; }
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-12}

source "$top/tools/bench/lib.sh"
read -r dp50 dp99 < <(ddsperf_rtt listener "$secs")
read -r dw50 dw99 < <(ddsperf_rtt waitset "$secs")

# herding_dds layer: the same pattern with our types and QoS profiles
"$bench" pong &
bpid=$!
read -r c50 c99 cmean < <("$bench" ping cmd "$count")
read -r w50 w99 wmean < <("$bench" ping world "$count")
kill -INT $bpid; wait $bpid || true

# The same VelocityCommand pattern written directly on the C API: the layer's own cost is the
# difference between this row and the herding_dds row.
raw="$top/install/herding_msgs/lib/herding_msgs/bench_roundtrip_raw"
export CYCLONEDDS_URI="file://$top/install/herding_dds/share/herding_dds/cyclonedds_localhost.xml"
"$raw" pong &
rpid=$!
read -r r50 r99 < <("$raw" ping "$count")
kill $rpid; wait $rpid 2>/dev/null || true
unset CYCLONEDDS_URI

ratio() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.2f", a/b}'; }
printf '%-36s %9s %9s %16s %16s\n' "round trip (2 processes, loopback)" "p50 [us]" "p99 [us]" "/ddsperf listen" "/ddsperf waitset"
row() { printf '%-36s %9s %9s %16s %16s\n' "$1" "$2" "$3" "$(ratio "$2" "$dp50")" "$(ratio "$2" "$dw50")"; }
row "ddsperf round trip, listener (12 B)" "$dp50" "$dp99"
row "ddsperf round trip, waitset (12 B)" "$dw50" "$dw99"
row "C API directly, VelocityCommand" "$r50" "$r99"
row "herding_dds VelocityCommand" "$c50" "$c99"
row "herding_dds WorldState (20 robots)" "$w50" "$w99"
