/* A Cyclone DDS 0.10 program that reads or writes plexus::msg::Scalar, to test that Plexus
 * (Fast DDS 2.9) interoperates with another DDS vendor. The type comes from the repository's
 * idl/common.idl and idl/signals.idl, compiled by Cyclone's idlc at build time.
 *
 *   cyclone_peer read TOPIC COUNT TIMEOUT_S [DOMAIN]
 *     Takes COUNT samples (or gives up after TIMEOUT_S seconds) and prints one line per sample
 *     on stdout: "seq=<seq> stamp_ns=<stamp_ns> value=<value>" (value with 17 digits).
 *     Exit 0 when COUNT samples arrived, 1 on timeout.
 *
 *   cyclone_peer write TOPIC COUNT RATE_HZ [DOMAIN]
 *     Waits (at most 20 s) for a reader to match, then writes COUNT samples at RATE_HZ, sample
 *     i (from 1) being seq=i, stamp_ns=PEER_STAMP_BASE+i, value=PEER_VALUE(i) (see below), and
 *     prints the same lines as read for each; then waits (at most 10 s) until every matched
 *     reader acknowledged them all. Exit 0 when they did, 1 otherwise.
 *
 * Both print "cyclone_peer: ready" on stderr once their endpoint exists. Exit 2: usage or DDS
 * error. QoS: reliable, keep last, volatile; everything else is Cyclone's default, and so is the
 * configuration (CYCLONEDDS_URI unset or empty). DOMAIN: the DDS domain id, 0 by default.
 * With these defaults Cyclone 0.10.2 writes XCDR1 for this @final type (its writers offer XCDR1
 * then XCDR2 and use the first; its readers accept both) and announces its type information;
 * Plexus sends none (no type objects) and reads and writes XCDR1.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "signals.h"

/* What "write" sends: a stamp far beyond 32 bits, values exact in binary. */
#define PEER_STAMP_BASE UINT64_C(1000000000000000000)
#define PEER_VALUE(seq) ((double)(seq) / 4.0 - 10.0)

enum { kHistoryDepth = 64, kBatch = 16 };

static int64_t NowNs(void) {
  struct timespec now;
  clock_gettime(CLOCK_MONOTONIC, &now);
  return (int64_t)now.tv_sec * 1000000000 + now.tv_nsec;
}

static void PrintSample(const plexus_msg_Scalar* sample) {
  printf("seq=%" PRIu64 " stamp_ns=%" PRIu64 " value=%.17g\n", (uint64_t)sample->header.seq,
         (uint64_t)sample->header.stamp_ns, sample->value);
}

static int Fail(const char* what, dds_return_t rc) {
  fprintf(stderr, "cyclone_peer: %s failed: %s\n", what, dds_strretcode(rc));
  return 2;
}

static int ParseCount(const char* text, long long min, long long max, long long* out) {
  char* end = NULL;
  errno = 0;
  const long long value = strtoll(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || value < min || value > max) return 0;
  *out = value;
  return 1;
}

static int Read(dds_entity_t participant, dds_entity_t topic, long long count,
                long long timeout_s) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, kHistoryDepth);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (reader < 0) return Fail("dds_create_reader", reader);
  const dds_entity_t condition = dds_create_readcondition(reader, DDS_ANY_STATE);
  const dds_entity_t waitset = dds_create_waitset(participant);
  if (condition < 0 || waitset < 0)
    return Fail("creating the waitset", condition < 0 ? condition : waitset);
  dds_return_t rc = dds_waitset_attach(waitset, condition, reader);
  if (rc < 0) return Fail("dds_waitset_attach", rc);
  fprintf(stderr, "cyclone_peer: ready\n");

  const int64_t deadline = NowNs() + timeout_s * 1000000000;
  long long received = 0;
  while (received < count) {
    const int64_t left = deadline - NowNs();
    if (left <= 0) break;
    rc = dds_waitset_wait(waitset, NULL, 0, left);
    if (rc < 0) return Fail("dds_waitset_wait", rc);
    void* samples[kBatch] = {NULL};
    dds_sample_info_t infos[kBatch];
    const dds_return_t taken = dds_take(reader, samples, infos, kBatch, kBatch);
    if (taken < 0) return Fail("dds_take", taken);
    for (dds_return_t i = 0; i < taken && received < count; ++i) {
      if (!infos[i].valid_data) continue;
      PrintSample((const plexus_msg_Scalar*)samples[i]);
      ++received;
    }
    if (taken > 0) dds_return_loan(reader, samples, taken);
  }
  fflush(stdout);
  fprintf(stderr, "cyclone_peer: received %lld of %lld samples\n", received, count);
  return received == count ? 0 : 1;
}

static int Write(dds_entity_t participant, dds_entity_t topic, long long count, long long rate_hz) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, kHistoryDepth);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (writer < 0) return Fail("dds_create_writer", writer);
  dds_return_t rc = dds_set_status_mask(writer, DDS_PUBLICATION_MATCHED_STATUS);
  if (rc < 0) return Fail("dds_set_status_mask", rc);
  const dds_entity_t waitset = dds_create_waitset(participant);
  if (waitset < 0) return Fail("dds_create_waitset", waitset);
  rc = dds_waitset_attach(waitset, writer, writer);
  if (rc < 0) return Fail("dds_waitset_attach", rc);
  fprintf(stderr, "cyclone_peer: ready\n");

  /* Samples written before a volatile reader matched are not for it: wait for one. */
  const int64_t match_deadline = NowNs() + DDS_SECS(20);
  dds_publication_matched_status_t matched;
  for (;;) {
    rc = dds_get_publication_matched_status(writer, &matched);
    if (rc < 0) return Fail("dds_get_publication_matched_status", rc);
    if (matched.current_count > 0) break;
    const int64_t left = match_deadline - NowNs();
    if (left <= 0) {
      fprintf(stderr, "cyclone_peer: no reader matched on topic within 20 s\n");
      return 1;
    }
    rc = dds_waitset_wait(waitset, NULL, 0, left);
    if (rc < 0) return Fail("dds_waitset_wait", rc);
  }
  fprintf(stderr, "cyclone_peer: matched %" PRIu32 " reader(s)\n", matched.current_count);
  /* Matching is seen per side: give the remote reader a moment to match this writer too. */
  dds_sleepfor(DDS_MSECS(500));

  const int64_t period = DDS_SECS(1) / rate_hz;
  int64_t next = NowNs();
  for (long long i = 1; i <= count; ++i) {
    plexus_msg_Scalar sample;
    memset(&sample, 0, sizeof sample);
    sample.header.seq = (uint64_t)i;
    sample.header.stamp_ns = PEER_STAMP_BASE + (uint64_t)i;
    sample.value = PEER_VALUE(i);
    rc = dds_write(writer, &sample);
    if (rc < 0) return Fail("dds_write", rc);
    PrintSample(&sample);
    next += period;
    const struct timespec at = {(time_t)(next / 1000000000), (long)(next % 1000000000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, NULL) == EINTR) {
    }
  }
  fflush(stdout);
  rc = dds_wait_for_acks(writer, DDS_SECS(10));
  if (rc < 0) {
    fprintf(stderr, "cyclone_peer: the readers did not acknowledge every sample: %s\n",
            dds_strretcode(rc));
    return 1;
  }
  fprintf(stderr, "cyclone_peer: wrote %lld samples, all acknowledged\n", count);
  return 0;
}

int main(int argc, char** argv) {
  long long count = 0;
  long long last = 0;
  long long domain = 0;
  const int known = argc >= 5 && argc <= 6;
  const int reading = known && strcmp(argv[1], "read") == 0;
  const int writing = known && strcmp(argv[1], "write") == 0;
  if ((!reading && !writing) || !ParseCount(argv[3], 1, 1000000, &count) ||
      !ParseCount(argv[4], 1, 100000, &last) ||
      (argc == 6 && !ParseCount(argv[5], 0, 232, &domain))) {
    fprintf(stderr,
            "usage: cyclone_peer read TOPIC COUNT TIMEOUT_S [DOMAIN]\n"
            "       cyclone_peer write TOPIC COUNT RATE_HZ [DOMAIN]\n"
            "COUNT 1 to 1000000, TIMEOUT_S and RATE_HZ 1 to 100000, DOMAIN 0 to 232 (default 0)\n");
    return 2;
  }
  const dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (participant < 0) return Fail("dds_create_participant", participant);
  const dds_entity_t topic =
      dds_create_topic(participant, &plexus_msg_Scalar_desc, argv[2], NULL, NULL);
  if (topic < 0) return Fail("dds_create_topic", topic);
  const int result =
      reading ? Read(participant, topic, count, last) : Write(participant, topic, count, last);
  dds_delete(participant);
  return result;
}
