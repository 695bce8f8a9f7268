# Shared pieces of the benchmark scripts; source it after setting $top (the workspace root).

# ddsperf_rtt MODE [SECONDS]: ddsperf ping/pong round trip of its 12-byte sample under the
# loopback-only configuration (tools/ddsperf-local), MODE listener (ddsperf's default: the
# reply leaves from the receive thread) or waitset (an application thread wakes and takes, as
# herding's programs do). Prints "p50_us p99_us" of the last reporting second.
ddsperf_rtt() {
  local secs=${2:-5}
  "$top/tools/ddsperf-local" -D$((secs + 2)) pong "$1" >/dev/null 2>&1 &
  local pong_pid=$!
  sleep 0.5
  local out
  out=$("$top/tools/ddsperf-local" -D"$secs" ping "$1" 2>&1)
  wait $pong_pid || true
  echo "$out" | awk '/ 50% /{for(i=1;i<=NF;i++){if($i=="50%")p=$(i+1); if($i=="99%")q=$(i+1)}} END{gsub("us","",p); gsub("us","",q); print p, q}'
}
