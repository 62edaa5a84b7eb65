/* ros2_echo: an independent reader of swirl's ROS 2 mirror, through Cyclone DDS (another vendor than the world's
 * Fast DDS), built from the same IDL (idl/ros2/ros2_mirror.idl) by Cyclone's own idlc. It does what
 * `ros2 topic echo /swirl/poses` would: subscribes to rt/swirl/poses and rt/swirl/markers with ROS 2's default
 * QoS and prints every sample as one JSON line on stdout.
 *
 * Usage: ros2_echo DOMAIN MIN_POSE_ARRAYS TIMEOUT_SECONDS
 * Exit: 0 after MIN_POSE_ARRAYS pose arrays and one marker array, 1 on timeout, 2 on bad arguments. */
#include "ros2_mirror.h"

#include <dds/dds.h>

#include <stdio.h>
#include <stdlib.h>

static void print_string(const char* s) {
  putchar('"');
  for (; s && *s; ++s) {
    if (*s == '"' || *s == '\\') putchar('\\');
    if ((unsigned char)*s >= 0x20) putchar(*s);
  }
  putchar('"');
}

static void print_poses(const geometry_msgs_msg_dds__PoseArray_* m) {
  printf("{\"topic\": \"poses\", \"sec\": %d, \"nanosec\": %u, \"frame_id\": ", m->header.stamp.sec,
         m->header.stamp.nanosec);
  print_string(m->header.frame_id);
  printf(", \"poses\": [");
  for (uint32_t k = 0; k < m->poses._length; ++k) {
    const geometry_msgs_msg_dds__Pose_* p = &m->poses._buffer[k];
    printf("%s[%.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g]", k ? ", " : "", p->position.x, p->position.y,
           p->position.z, p->orientation.x, p->orientation.y, p->orientation.z, p->orientation.w);
  }
  printf("]}\n");
}

static void print_markers(const visualization_msgs_msg_dds__MarkerArray_* m) {
  printf("{\"topic\": \"markers\", \"markers\": [");
  for (uint32_t k = 0; k < m->markers._length; ++k) {
    const visualization_msgs_msg_dds__Marker_* r = &m->markers._buffer[k];
    printf("%s{\"ns\": ", k ? ", " : "");
    print_string(r->ns);
    printf(", \"id\": %d, \"type\": %d, \"action\": %d, \"sec\": %d, \"nanosec\": %u, \"position\": [%.17g, %.17g, %.17g], "
           "\"scale\": [%.17g, %.17g, %.17g], \"points\": [",
           r->id, r->type, r->action, r->header.stamp.sec, r->header.stamp.nanosec, r->pose.position.x,
           r->pose.position.y, r->pose.position.z, r->scale.x, r->scale.y, r->scale.z);
    for (uint32_t j = 0; j < r->points._length; ++j)
      printf("%s[%.9g, %.9g, %.9g]", j ? ", " : "", r->points._buffer[j].x, r->points._buffer[j].y,
             r->points._buffer[j].z);
    printf("], \"text\": ");
    print_string(r->text);
    printf("}");
  }
  printf("]}\n");
}

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: ros2_echo DOMAIN MIN_POSE_ARRAYS TIMEOUT_SECONDS\n");
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const long wanted = atol(argv[2]);
  const double timeout = atof(argv[3]);

  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "ros2_echo: dds_create_participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  const dds_entity_t poses_topic =
      dds_create_topic(participant, &geometry_msgs_msg_dds__PoseArray__desc, "rt/swirl/poses", NULL, NULL);
  const dds_entity_t markers_topic =
      dds_create_topic(participant, &visualization_msgs_msg_dds__MarkerArray__desc, "rt/swirl/markers", NULL, NULL);
  dds_qos_t* qos = dds_create_qos(); /* ROS 2's default: reliable, volatile, keep last 10 */
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t poses_reader = dds_create_reader(participant, poses_topic, qos, NULL);
  const dds_entity_t markers_reader = dds_create_reader(participant, markers_topic, qos, NULL);
  dds_delete_qos(qos);
  if (poses_reader < 0 || markers_reader < 0) {
    fprintf(stderr, "ros2_echo: cannot create the readers\n");
    return 1;
  }

  long poses = 0, markers = 0;
  const dds_time_t give_up = dds_time() + (dds_time_t)(timeout * 1e9);
  while ((poses < wanted || markers < 1) && dds_time() < give_up) {
    void* samples[16] = {NULL};
    dds_sample_info_t infos[16];
    int n = dds_take(poses_reader, samples, infos, 16, 16);
    for (int k = 0; k < n; ++k)
      if (infos[k].valid_data) {
        print_poses((const geometry_msgs_msg_dds__PoseArray_*)samples[k]);
        ++poses;
      }
    if (n > 0) dds_return_loan(poses_reader, samples, n);
    void* msamples[16] = {NULL};
    n = dds_take(markers_reader, msamples, infos, 16, 16);
    for (int k = 0; k < n; ++k)
      if (infos[k].valid_data) {
        print_markers((const visualization_msgs_msg_dds__MarkerArray_*)msamples[k]);
        ++markers;
      }
    if (n > 0) dds_return_loan(markers_reader, msamples, n);
    fflush(stdout);
    dds_sleepfor(DDS_MSECS(5));
  }
  dds_delete(participant);
  fprintf(stderr, "ros2_echo: %ld pose arrays, %ld marker arrays\n", poses, markers);
  return poses >= wanted && markers >= 1 ? 0 : 1;
}
