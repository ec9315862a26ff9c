/* fcs_cyclone_subscriber --domain N --out CSV [--duration S]
 *
 * A Cyclone DDS participant of another vendor than the node set (Fast DDS), for
 * tests/dds/test_cyclone_interop.py. Its types come from the fcs IDL files, put
 * through Cyclone's own idlc at build time (tests/dds/cyclone/CMakeLists.txt).
 *
 * It subscribes fcs/actuators/command (type "fcs::msg::ActuatorCommand", RELIABLE,
 * VOLATILE) and writes every sample it decodes to CSV, one row a sample, every field:
 *   header.seq,header.version,header.stamp_ns,header.sample_stamp_ns,header.step,header.strength,
 *   delta_cmd_rad[0],delta_cmd_rad[1],delta_cmd_rad[2],mode
 * (the column names of fcs_record's actuators_command.csv, the IDL field names of
 * docs/recording.md; a field added to the IDL needs its column here too: this decoder is
 * deliberately not ours)
 * (doubles at %.17g: lossless). It reads the DCPSParticipant built-in topic too and
 * prints a line "participant NAME GUID at T s" for each other participant it discovers
 * (T: seconds since its own participant was created), and "first sample at T s".
 * At the end (after S seconds, or on SIGINT/SIGTERM) it prints
 *   participants discovered: N
 *   samples decoded: M
 * Configure Cyclone with CYCLONEDDS_URI (the test: interface lo, multicast on).
 * Exit 0, 1 on a DDS error, 2 on bad arguments. */
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "actuators.h"
#include "dds/dds.h"

#define MAX_PARTICIPANTS 256
#define BATCH 64

static volatile sig_atomic_t stop_requested = 0;

static void on_signal(int sig) {
  (void)sig;
  stop_requested = 1;
}

static int usage(const char* prog) {
  fprintf(stderr, "usage: %s --domain N --out CSV [--duration S]\n", prog);
  return 2;
}

static int check(dds_return_t rc, const char* what) {
  if (rc < 0) {
    fprintf(stderr, "fcs_cyclone_subscriber: %s: %s\n", what, dds_strretcode(rc));
    return 1;
  }
  return 0;
}

/* The other participants seen alive so far (by GUID), this one left out. */
static dds_guid_t seen[MAX_PARTICIPANTS];
static size_t n_seen = 0;

static dds_time_t t_start = 0;

static double since_start(void) { return (double)(dds_time() - t_start) * 1e-9; }

static void note_participant(const dds_builtintopic_participant_t* p, const dds_guid_t* self) {
  if (memcmp(&p->key, self, sizeof p->key) == 0) return;
  for (size_t i = 0; i < n_seen; i++)
    if (memcmp(&seen[i], &p->key, sizeof p->key) == 0) return;
  if (n_seen == MAX_PARTICIPANTS) return;
  seen[n_seen++] = p->key;
  char* name = NULL;
  if (!(p->qos && dds_qget_entity_name(p->qos, &name))) name = NULL;
  printf("participant %s ", name && name[0] ? name : "(unnamed)");
  for (size_t i = 0; i < sizeof p->key.v; i++) printf("%02x", p->key.v[i]);
  printf(" at %.3f s\n", since_start());
  fflush(stdout);
  dds_free(name);
}

int main(int argc, char** argv) {
  long domain = -1;
  const char* out_path = NULL;
  double duration_s = 0.0;
  for (int i = 1; i < argc; i++) {
    if (i + 1 < argc && strcmp(argv[i], "--domain") == 0) {
      char* end = NULL;
      domain = strtol(argv[++i], &end, 10);
      if (*end != '\0' || domain < 0 || domain > 232) return usage(argv[0]);
    } else if (i + 1 < argc && strcmp(argv[i], "--out") == 0) {
      out_path = argv[++i];
    } else if (i + 1 < argc && strcmp(argv[i], "--duration") == 0) {
      char* end = NULL;
      duration_s = strtod(argv[++i], &end);
      if (*end != '\0' || duration_s < 0.0) return usage(argv[0]);
    } else {
      return usage(argv[0]);
    }
  }
  if (domain < 0 || out_path == NULL) return usage(argv[0]);

  FILE* out = fopen(out_path, "w");
  if (out == NULL) {
    fprintf(stderr, "fcs_cyclone_subscriber: cannot write %s\n", out_path);
    return 1;
  }
  fprintf(out,
          "header.seq,header.version,header.stamp_ns,header.sample_stamp_ns,header.step,header.strength,"
          "delta_cmd_rad[0],delta_cmd_rad[1],delta_cmd_rad[2],mode\n");
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);

  t_start = dds_time();
  const dds_entity_t pp = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (check(pp, "dds_create_participant")) return 1;
  dds_guid_t self;
  if (check(dds_get_guid(pp, &self), "dds_get_guid")) return 1;

  const dds_entity_t topic = dds_create_topic(pp, &fcs_msg_ActuatorCommand_desc, "fcs/actuators/command", NULL, NULL);
  if (check(topic, "dds_create_topic")) return 1;
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1000);
  const dds_entity_t reader = dds_create_reader(pp, topic, qos, NULL);
  dds_delete_qos(qos);
  if (check(reader, "dds_create_reader fcs/actuators/command")) return 1;
  const dds_entity_t participants = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, NULL, NULL);
  if (check(participants, "dds_create_reader DCPSParticipant")) return 1;

  const dds_entity_t ws = dds_create_waitset(pp);
  if (check(ws, "dds_create_waitset")) return 1;
  if (check(dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS), "dds_set_status_mask") ||
      check(dds_set_status_mask(participants, DDS_DATA_AVAILABLE_STATUS), "dds_set_status_mask") ||
      check(dds_waitset_attach(ws, reader, reader), "dds_waitset_attach") ||
      check(dds_waitset_attach(ws, participants, participants), "dds_waitset_attach"))
    return 1;

  const dds_time_t end = duration_s > 0.0 ? dds_time() + (dds_time_t)(duration_s * 1e9) : DDS_NEVER;
  fcs_msg_ActuatorCommand cmds[BATCH];
  void* cmd_ptrs[BATCH];
  for (int i = 0; i < BATCH; i++) cmd_ptrs[i] = &cmds[i];
  dds_sample_info_t infos[BATCH];
  unsigned long long decoded = 0;
  int failed = 0;
  while (!stop_requested && dds_time() < end && !failed) {
    /* (a bounded wait, so that a stop request or the end of --duration is seen within 50 ms) */
    if (check(dds_waitset_wait(ws, NULL, 0, DDS_MSECS(50)), "dds_waitset_wait")) failed = 1;
    for (;;) {
      const dds_return_t n = dds_take(reader, cmd_ptrs, infos, BATCH, BATCH);
      if (check(n, "dds_take fcs/actuators/command")) {
        failed = 1;
        break;
      }
      for (int i = 0; i < n; i++) {
        if (!infos[i].valid_data) continue;
        const fcs_msg_ActuatorCommand* c = &cmds[i];
        if (decoded == 0) {
          printf("first sample at %.3f s\n", since_start());
          fflush(stdout);
        }
        fprintf(out, "%llu,%u,%llu,%llu,%lld,%u,%.17g,%.17g,%.17g,%d\n", (unsigned long long)c->header.seq,
                (unsigned)c->header.version, (unsigned long long)c->header.stamp_ns,
                (unsigned long long)c->header.sample_stamp_ns, (long long)c->header.step,
                (unsigned)c->header.strength, c->delta_cmd_rad[0], c->delta_cmd_rad[1], c->delta_cmd_rad[2],
                (int)c->mode);
        decoded++;
      }
      if (n < BATCH) break;
    }
    for (;;) {
      void* loans[BATCH] = {NULL};
      const dds_return_t n = dds_take(participants, loans, infos, BATCH, BATCH);
      if (check(n, "dds_take DCPSParticipant")) {
        failed = 1;
        break;
      }
      for (int i = 0; i < n; i++)
        if (infos[i].valid_data) note_participant((const dds_builtintopic_participant_t*)loans[i], &self);
      if (n > 0) dds_return_loan(participants, loans, n);
      if (n < BATCH) break;
    }
  }
  fclose(out);
  printf("participants discovered: %zu\n", n_seen);
  printf("samples decoded: %llu\n", decoded);
  fflush(stdout);
  if (check(dds_delete(pp), "dds_delete")) failed = 1;
  return failed ? 1 : 0;
}
