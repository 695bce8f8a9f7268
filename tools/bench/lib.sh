# Shared pieces of the benchmark scripts; source it after setting $top (the workspace root).

# ddsperf_rtt MODE [SECONDS]: ddsperf ping/pong round trip of its 12-byte sample under the
# loopback-only configuration (tools/ddsperf-local), MODE listener (ddsperf's default: the
# reply leaves from the receive thread, as herding's agents answer) or waitset (an application
# thread wakes and takes). Prints "p50_us p99_us" of the last reporting second.
# ddsperf reports a one-way latency, half the measured round trip (its ping handler records
# (now - sent) / 2; its "cnt" per second times that "mean" is 0.5 s of ping-pong), so the
# figures are doubled here: this is the round trip, comparable with a lockstep round.
# Benchmark figures in docs/performance.md before 2026-12-13 used the half value.
ddsperf_rtt() {
  local secs=${2:-5}
  # On the caller's domain (ROS_DOMAIN_ID), not Cyclone's default 0 that others may use.
  local domain=()
  [ -n "${ROS_DOMAIN_ID:-}" ] && domain=(-i "$ROS_DOMAIN_ID")
  "$top/tools/ddsperf-local" "${domain[@]}" -D$((secs + 2)) pong "$1" >/dev/null 2>&1 &
  local pong_pid=$!
  sleep 0.5
  local out
  out=$("$top/tools/ddsperf-local" "${domain[@]}" -D"$secs" ping "$1" 2>&1)
  wait $pong_pid || true
  # The cross-check on stderr: ping-pong back to back, so one second holds cnt round trips.
  echo "$out" | awk -v mode="$1" '/ 50% /{for(i=1;i<=NF;i++){if($i=="50%")p=$(i+1); if($i=="99%")q=$(i+1); if($i=="mean")m=$(i+1); if($i=="cnt")c=$(i+1)}}
    END{gsub("us","",p); gsub("us","",q); gsub("us","",m);
        if (c > 0) printf "ddsperf %s: %d round trips in the last second (%.1f us each), 2 x mean latency %.1f us\n", mode, c, 1e6/c, 2*m > "/dev/stderr";
        printf "%.3f %.3f\n", 2*p, 2*q}'
}

# ddsperf_after MODE P50_BEFORE P99_BEFORE: measures MODE again after the benchmark and prints
# the mean of both "p50_us p99_us". This VM's speed drifts by up to 2x within an hour; a
# reference taken only before the run can come from another phase than the run itself. A
# drift of more than 20 % is reported on stderr (rerun on a quieter machine).
ddsperf_after() {
  local a50 a99
  read -r a50 a99 < <(ddsperf_rtt "$1")
  awk -v m="$1" -v b50="$2" -v b99="$3" -v a50="$a50" -v a99="$a99" 'BEGIN{
    if (b50 > 0 && (a50 / b50 > 1.2 || b50 / a50 > 1.2))
      printf "ddsperf %s drifted during the run: %.1f us before, %.1f us after\n", m, b50, a50 > "/dev/stderr";
    printf "%.3f %.3f\n", (b50 + a50) / 2, (b99 + a99) / 2}'
}

# busy_cpu_us: CPU time all cores have spent busy since boot (user, nice, system, irq, softirq
# from /proc/stat; idle, iowait and steal excluded), in microseconds. The difference of two
# readings is the CPU a benchmark window cost, whoever spent it.
busy_cpu_us() {
  awk -v hz="$(getconf CLK_TCK)" '/^cpu /{printf "%.0f\n", ($2 + $3 + $4 + $7 + $8) * 1e6 / hz; exit}' /proc/stat
}

# ddsperf_cpu_per_rtt MODE: CPU (both processes, kernel included) one ddsperf ping/pong round
# trip costs, in microseconds: busy CPU over two seconds of steady ping-pong divided by the
# round trips ddsperf counted in them. Two packets per round trip, so half of it is what one
# packet costs, sender and receiver together, on this machine.
ddsperf_cpu_per_rtt() {
  "$top/tools/ddsperf-local" -D6 pong "$1" >/dev/null 2>&1 &
  local pong_pid=$!
  sleep 0.5
  local out="$(mktemp)"
  "$top/tools/ddsperf-local" -D5 ping "$1" >"$out" 2>&1 &
  local ping_pid=$!
  sleep 2
  local c0 c1
  c0=$(busy_cpu_us)
  sleep 2
  c1=$(busy_cpu_us)
  wait $ping_pid $pong_pid || true
  # The per-second reports stamped 2-4 s cover the window (approximately: ddsperf's seconds
  # start at its own start, 0.5 s after pong's).
  awk -v c=$((c1 - c0)) '/ 50% /{t=$2+0; for(i=1;i<=NF;i++) if($i=="cnt") n=$(i+1); if (t > 2.5 && t <= 4.5) s+=n}
    END{if (s > 0) printf "%.1f\n", c / s; else print "nan"}' "$out"
  rm -f "$out"
}

# runner_setup DEFAULT_DOMAIN: $runner, the built workspace's experiment_runner (an error
# if not built), its environment sourced, ROS_DOMAIN_ID (default DEFAULT_DOMAIN) exported and a
# scratch folder $work, removed at exit unless KEEP=1 (then its path is printed).
runner_setup() {
  runner=$top/install/experiment_runner/bin/experiment_runner
  [ -x "$runner" ] || { echo "build the workspace first (colcon build)" >&2; exit 1; }
  set +u
  source "$top/install/setup.bash"
  set -u
  export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-$1}
  work=$(mktemp -d)
  if [ "${KEEP:-0}" = 1 ]; then
    echo "episode folders in $work" >&2
  else
    trap 'rm -rf "$work"' EXIT
  fi
}
