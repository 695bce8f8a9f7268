/* The round trip of bench_roundtrip written directly against Cyclone's C API (same type,
 * same QoS, waitset on the reader, take into a caller buffer): the reference that separates
 * the cost of the pattern from the cost of the herding_dds layer.
 *   bench_roundtrip_raw pong          echo until killed
 *   bench_roundtrip_raw ping COUNT    prints "p50_us p99_us" */
#include <dds/dds.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "herding_msgs/msg/VelocityCommand.h"

static void fail(const char* what, dds_return_t rc) {
  fprintf(stderr, "bench_roundtrip_raw: %s failed: %s\n", what, dds_strretcode(rc));
  exit(1);
}
static dds_return_t ok(dds_return_t rc, const char* what) {
  if (rc < 0) fail(what, rc);
  return rc;
}
static double now_us(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec * 1e6 + (double)t.tv_nsec / 1e3;
}
static int by_value(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return x < y ? -1 : x > y;
}

int main(int argc, char** argv) {
  if (argc < 2 || strcmp(argv[1], "--help") == 0) {
    printf(
        "usage: bench_roundtrip_raw pong | ping COUNT\n"
        "Needs CYCLONEDDS_URI set to herding's loopback configuration "
        "(tools/bench/dds_roundtrip.sh).\n");
    return argc < 2 ? 2 : 0;
  }
  const char* uri = getenv("CYCLONEDDS_URI");
  if (uri == NULL || strstr(uri, "cyclonedds_localhost.xml") == NULL) {
    fprintf(stderr,
            "bench_roundtrip_raw: refusing to run without herding's loopback CYCLONEDDS_URI\n");
    return 2;
  }
  const int is_ping = strcmp(argv[1], "ping") == 0;
  const dds_entity_t p = ok(dds_create_participant(DDS_DOMAIN_DEFAULT, NULL, NULL), "participant");
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  const dds_topic_descriptor_t* d = &herding_msgs_msg_dds__VelocityCommand__desc;
  const dds_entity_t ta = ok(dds_create_topic(p, d, "rt/bench/cmd_ping", q, NULL), "topic");
  const dds_entity_t tb = ok(dds_create_topic(p, d, "rt/bench/cmd_pong", q, NULL), "topic");
  const dds_entity_t w = ok(dds_create_writer(p, is_ping ? ta : tb, q, NULL), "writer");
  const dds_entity_t r = ok(dds_create_reader(p, is_ping ? tb : ta, q, NULL), "reader");
  dds_delete_qos(q);
  const dds_entity_t ws = ok(dds_create_waitset(p), "waitset");
  ok(dds_set_status_mask(r, DDS_DATA_AVAILABLE_STATUS), "status mask");
  ok(dds_waitset_attach(ws, r, 0), "attach");
  herding_msgs_msg_dds__VelocityCommand_ out = {1, 0, 0.3, -0.2}, in;
  void* buf[1] = {&in};
  dds_sample_info_t si;
  if (!is_ping) {
    for (;;) {
      ok(dds_waitset_wait(ws, NULL, 0, DDS_INFINITY), "wait");
      while (ok(dds_take(r, buf, &si, 1, 1), "take") > 0) ok(dds_write(w, &in), "write");
    }
  }
  const int n = argc > 2 ? atoi(argv[2]) : 10000;
  if (n <= 0) fail("COUNT", DDS_RETCODE_BAD_PARAMETER);
  dds_publication_matched_status_t st = {0};
  for (int i = 0; i < 2000 && st.current_count == 0; ++i) {
    dds_sleepfor(DDS_MSECS(10));
    ok(dds_get_publication_matched_status(w, &st), "matched");
  }
  double* rtt = malloc(sizeof(double) * (size_t)n);
  for (int i = -n / 10; i < n; ++i) {
    out.tick = (uint64_t)((int64_t)i + n); /* i >= -n / 10: never negative */
    const double t0 = now_us();
    ok(dds_write(w, &out), "write");
    for (;;) {
      if (ok(dds_waitset_wait(ws, NULL, 0, DDS_SECS(2)), "wait") == 0)
        fail("reply", DDS_RETCODE_TIMEOUT);
      if (ok(dds_take(r, buf, &si, 1, 1), "take") > 0 && si.valid_data && in.tick == out.tick)
        break;
    }
    if (i >= 0) rtt[i] = now_us() - t0;
  }
  qsort(rtt, (size_t)n, sizeof(double), by_value);
  printf("%.2f %.2f\n", rtt[n / 2], rtt[n * 99 / 100]);
  free(rtt);
  dds_delete(p);
  return 0;
}
