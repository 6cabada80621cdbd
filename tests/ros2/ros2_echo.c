/* fdir_ros2_echo: a stock Cyclone DDS subscriber that reads a team as a ROS 2 node would, with
 * types generated (idlc, at build time) from the ROS 2 message package ros2/fdir_msgs/msg (the .msg files),
 * never from the project's own IDL or transport. Test support for integration.ros2_naming.
 *
 *   fdir_ros2_echo echo DOMAIN TOPIC TYPE COUNT SECONDS
 *       TYPE: VehicleState | PlantTruth | RunStatus. Subscribes to TOPIC (e.g. rt/fdir_state_1) with
 *       the type fdir_msgs::msg::dds_::TYPE_ and ROS 2's default QoS (reliable, volatile, keep last
 *       10); prints each sample as one JSON line until COUNT samples or SECONDS have passed.
 *   fdir_ros2_echo participants DOMAIN SECONDS
 *       Prints every participant discovered within SECONDS as a JSON line: its name and user data.
 *
 * The network configuration is Cyclone's own: $CYCLONEDDS_URI, as a ROS 2 user would set it.
 * Exit status: 0 printed what it was asked for (echo: at least one sample), 1 nothing arrived or DDS
 * failed, 2 bad command line. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dds/dds.h>

#include "fdir_ros2_msgs.h"

static void print_doubles(const char *key, const double *values, int count) {
  printf(",\"%s\":[", key);
  for (int i = 0; i < count; ++i) printf("%s%.17g", i ? "," : "", values[i]);
  printf("]");
}

static int bounded(int32_t n, int max) { return n < 0 ? 0 : (n > max ? max : n); }

static void print_sample(const char *type, const void *sample) {
  if (strcmp(type, "VehicleState") == 0) {
    const fdir_msgs_msg_dds__VehicleState_ *s = sample;
    printf("{\"vehicle\":%" PRId32 ",\"step\":%" PRId64 ",\"t\":%.17g,\"n\":%" PRId32 ",\"m\":%" PRId32
           ",\"fdir_reports\":%" PRId32 ",\"run_id\":\"%016" PRIx64 "\"",
           s->vehicle, s->step, s->t, s->n, s->m, s->fdir_reports, s->run_id);
    print_doubles("x", s->x, bounded(s->n, 12));
    print_doubles("u0", s->u0, bounded(s->m, 6));
  } else if (strcmp(type, "PlantTruth") == 0) {
    const fdir_msgs_msg_dds__PlantTruth_ *s = sample;
    printf("{\"vehicle\":%" PRId32 ",\"step\":%" PRId64 ",\"t\":%.17g,\"n\":%" PRId32 ",\"m\":%" PRId32
           ",\"command_step\":%" PRId64 ",\"run_id\":\"%016" PRIx64 "\"",
           s->vehicle, s->step, s->t, s->n, s->m, s->command_step, s->run_id);
    print_doubles("x", s->x, bounded(s->n, 12));
    print_doubles("u_applied", s->u_applied, bounded(s->m, 6));
  } else {
    const fdir_msgs_msg_dds__RunStatus_ *s = sample;
    printf("{\"state\":%" PRId32 ",\"step\":%" PRId64 ",\"steps_total\":%" PRId64 ",\"t\":%.17g,\"run_id\":\"%016" PRIx64 "\"",
           s->state, s->step, s->steps_total, s->t, s->run_id);
  }
  printf("}\n");
  fflush(stdout);
}

static int echo(dds_entity_t participant, const char *topic_name, const char *type, long count, double seconds) {
  const dds_topic_descriptor_t *descriptor;
  if (strcmp(type, "VehicleState") == 0) descriptor = &fdir_msgs_msg_dds__VehicleState__desc;
  else if (strcmp(type, "PlantTruth") == 0) descriptor = &fdir_msgs_msg_dds__PlantTruth__desc;
  else if (strcmp(type, "RunStatus") == 0) descriptor = &fdir_msgs_msg_dds__RunStatus__desc;
  else {
    fprintf(stderr, "fdir_ros2_echo: TYPE '%s': expected VehicleState, PlantTruth or RunStatus\n", type);
    return 2;
  }
  const dds_entity_t topic = dds_create_topic(participant, descriptor, topic_name, NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "fdir_ros2_echo: dds_create_topic '%s': %s\n", topic_name, dds_strretcode(topic));
    return 1;
  }
  dds_qos_t *qos = dds_create_qos();  /* ROS 2's default subscription QoS */
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (reader < 0) {
    fprintf(stderr, "fdir_ros2_echo: dds_create_reader: %s\n", dds_strretcode(reader));
    return 1;
  }
  /* Large enough for any of the three types. */
  union {
    fdir_msgs_msg_dds__VehicleState_ state;
    fdir_msgs_msg_dds__PlantTruth_ truth;
    fdir_msgs_msg_dds__RunStatus_ status;
  } sample;
  void *buffers[1] = {&sample};
  dds_sample_info_t info;
  long printed = 0;
  const dds_time_t until = dds_time() + (dds_time_t)(seconds * 1e9);
  while (printed < count && dds_time() < until) {
    const dds_return_t n = dds_take(reader, buffers, &info, 1, 1);
    if (n < 0) {
      fprintf(stderr, "fdir_ros2_echo: dds_take: %s\n", dds_strretcode(n));
      return 1;
    }
    if (n == 0) {
      dds_sleepfor(DDS_MSECS(5));
      continue;
    }
    if (!info.valid_data) continue;
    print_sample(type, &sample);
    ++printed;
  }
  if (printed == 0) fprintf(stderr, "fdir_ros2_echo: no sample of %s (%s) within %g s\n", topic_name, type, seconds);
  return printed > 0 ? 0 : 1;
}

static int participants(dds_entity_t participant, double seconds) {
  const dds_entity_t reader = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, NULL, NULL);
  if (reader < 0) {
    fprintf(stderr, "fdir_ros2_echo: builtin participant reader: %s\n", dds_strretcode(reader));
    return 1;
  }
  dds_sleepfor((dds_duration_t)(seconds * 1e9));
  void *samples[64] = {NULL};
  dds_sample_info_t infos[64];
  const dds_return_t n = dds_read(reader, samples, infos, 64, 64);
  for (dds_return_t i = 0; i < n; ++i) {
    if (!infos[i].valid_data) continue;
    const dds_builtintopic_participant_t *p = samples[i];
    char *name = NULL;
    void *user = NULL;
    size_t user_size = 0;
    const int has_name = dds_qget_entity_name(p->qos, &name);
    dds_qget_userdata(p->qos, &user, &user_size);
    printf("{\"name\":\"");
    /* Names and user data are printed as JSON strings: printable ASCII only, the rest as '?'. */
    for (const char *c = has_name && name ? name : ""; *c; ++c) putchar(*c >= 0x20 && *c < 0x7f && *c != '"' && *c != '\\' ? *c : '?');
    printf("\",\"user_data\":\"");
    for (size_t k = 0; k < user_size; ++k) {
      const char c = ((const char *)user)[k];
      putchar(c >= 0x20 && c < 0x7f && c != '"' && c != '\\' ? c : '?');
    }
    printf("\"}\n");
    dds_free(name);
    dds_free(user);
  }
  if (n > 0) dds_return_loan(reader, samples, n);
  fflush(stdout);
  return n >= 0 ? 0 : 1;
}

int main(int argc, char **argv) {
  const int is_echo = argc == 7 && strcmp(argv[1], "echo") == 0;
  const int is_participants = argc == 4 && strcmp(argv[1], "participants") == 0;
  if (!is_echo && !is_participants) {
    fprintf(stderr, "usage: fdir_ros2_echo echo DOMAIN TOPIC TYPE COUNT SECONDS | participants DOMAIN SECONDS\n");
    return 2;
  }
  char *end = NULL;
  const long domain = strtol(argv[2], &end, 10);
  if (*end != '\0' || domain < 0 || domain > 232) {
    fprintf(stderr, "fdir_ros2_echo: DOMAIN '%s': expected 0..232\n", argv[2]);
    return 2;
  }
  const double seconds = strtod(argv[is_echo ? 6 : 3], &end);
  if (*end != '\0' || !(seconds > 0 && seconds < 3600)) {
    fprintf(stderr, "fdir_ros2_echo: SECONDS '%s': expected a number in (0, 3600)\n", argv[is_echo ? 6 : 3]);
    return 2;
  }
  long count = 0;
  if (is_echo) {
    count = strtol(argv[5], &end, 10);
    if (*end != '\0' || count < 1) {
      fprintf(stderr, "fdir_ros2_echo: COUNT '%s': expected a positive integer\n", argv[5]);
      return 2;
    }
  }
  const dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "fdir_ros2_echo: dds_create_participant: %s\n", dds_strretcode(participant));
    return 1;
  }
  const int status = is_echo ? echo(participant, argv[3], argv[4], count, seconds) : participants(participant, seconds);
  dds_delete(participant);
  return status;
}
