/* cyclone_agent: a swirl agent written against docs/interface.md and idl/swirl.idl alone, on Cyclone DDS (another
 * vendor than swirl's Fast DDS), with types made by Cyclone's own idlc. Its controller is a plain attractor, capped
 * at 1 m/s, with no conflict resolution: it is a stranger's agent, not swirl's.
 *
 * It announces itself every 0.5 s until an Admission with its incarnation comes; then it answers every sensing
 * sample with a command for that step. It leaves (five leaving commands) after --leave-at simulation seconds.
 *
 * Usage: cyclone_agent DOMAIN ID SX SY GX GY RADIUS DELTA [--lease SECONDS] [--leave-at T] [--timeout SECONDS]
 *                      [--representation 1|2]
 *   --lease: its participant's lease and its command writer's liveliness lease (default 1 s, swirl's; 0 leaves
 *   Cyclone's default participant lease, 10 s)
 *   --representation: XCDR1 (default, swirl's) or XCDR2 for every endpoint
 * Exit: 0 when the run finished with it arrived or left, or it left; 3 when the world rejected it; 4 when the run
 * finished with it not arrived; 1 on a timeout or a DDS error; 2 on bad arguments. */
#include "swirl.h"

#include <dds/dds.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int fail(const char* what, dds_return_t code) {
  fprintf(stderr, "cyclone_agent: %s: %s\n", what, dds_strretcode(code < 0 ? -code : code));
  return 1;
}

static int representation = 1; /* XCDR1 or XCDR2 */

/* swirl's wire QoS (docs/interface.md): XCDR1, and the reliability, durability and history of each topic. */
static dds_qos_t* wire_qos(int reliable, int transient_local, int32_t depth) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_SECS(1));
  dds_qset_durability(q, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  const dds_data_representation_id_t chosen[1] = {representation == 2 ? DDS_DATA_REPRESENTATION_XCDR2
                                                                      : DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(q, 1, chosen);
  return q;
}

static dds_entity_t topic(dds_entity_t participant, const dds_topic_descriptor_t* type, const char* name) {
  return dds_create_topic(participant, type, name, NULL, NULL);
}

typedef struct {
  int id;
  uint64_t incarnation;
  swirl_msg_Vec3 goal;
  dds_entity_t commands;
} Agent;

static void command(const Agent* a, uint64_t step, const swirl_msg_Vec3* u, int leaving) {
  swirl_msg_CommandSample c;
  memset(&c, 0, sizeof c);
  c.agent_id = a->id;
  c.incarnation = a->incarnation;
  c.step = step;
  c.leaving = leaving != 0;
  c.u = *u;
  c.ug = *u;  /* all of u is its purpose field */
  dds_write(a->commands, &c);
}

/* The attractor of eq. 11, capped at 1 m/s: the whole controller. */
static swirl_msg_Vec3 attractor(const Agent* a, const swirl_msg_Vec3* x) {
  swirl_msg_Vec3 u = {0.4 * (a->goal.x - x->x), 0.4 * (a->goal.y - x->y), 0.0};
  const double speed = sqrt(u.x * u.x + u.y * u.y);
  if (speed > 1.0) {
    u.x /= speed;
    u.y /= speed;
  }
  return u;
}

int main(int argc, char** argv) {
  if (argc < 9) {
    fprintf(stderr, "usage: cyclone_agent DOMAIN ID SX SY GX GY RADIUS DELTA [--lease S] [--leave-at T] [--timeout S]\n");
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  Agent a = {atoi(argv[2]), 0, {atof(argv[5]), atof(argv[6]), 0.0}, 0};
  double lease = 1.0, leave_at = -1.0, timeout = 120.0;
  for (int k = 9; k + 1 < argc; k += 2) {
    if (!strcmp(argv[k], "--lease")) lease = atof(argv[k + 1]);
    else if (!strcmp(argv[k], "--leave-at")) leave_at = atof(argv[k + 1]);
    else if (!strcmp(argv[k], "--timeout")) timeout = atof(argv[k + 1]);
    else if (!strcmp(argv[k], "--representation")) representation = atoi(argv[k + 1]);
    else {
      fprintf(stderr, "cyclone_agent: unknown option %s\n", argv[k]);
      return 2;
    }
  }
  srand((unsigned)(time(NULL) ^ (a.id * 2654435761u)));
  a.incarnation = ((uint64_t)rand() << 32) ^ (uint64_t)rand() ^ 1u;

  /* The participant lease swirl requires (docs/interface.md), announced every quarter lease. */
  if (lease > 0.0) {
    char config[256];
    snprintf(config, sizeof config,
             "<CycloneDDS><Domain><Discovery><LeaseDuration>%gs</LeaseDuration><SPDPInterval>%gs</SPDPInterval>"
             "</Discovery></Domain></CycloneDDS>",
             lease, lease / 4.0);
    const dds_entity_t d = dds_create_domain(domain, config);
    if (d < 0) return fail("dds_create_domain", d);
  }
  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) return fail("dds_create_participant", participant);
  char admission_name[64], sensing_name[64];
  snprintf(admission_name, sizeof admission_name, "swirl/admission/%d", a.id);
  snprintf(sensing_name, sizeof sensing_name, "swirl/sensing/%d", a.id);

  dds_qos_t* q = wire_qos(1, 1, 1);
  const dds_entity_t announcer = dds_create_writer(participant, topic(participant, &swirl_msg_Announcement_desc,
                                                                      "swirl/announce"), q, NULL);
  const dds_entity_t admissions = dds_create_reader(participant, topic(participant, &swirl_msg_Admission_desc,
                                                                        admission_name), q, NULL);
  dds_delete_qos(q);
  q = wire_qos(0, 0, 16);
  const dds_entity_t sensing = dds_create_reader(participant, topic(participant, &swirl_msg_SensingSample_desc,
                                                                     sensing_name), q, NULL);
  if (lease > 0.0) dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, (dds_duration_t)(lease * 1e9));
  a.commands = dds_create_writer(participant, topic(participant, &swirl_msg_CommandSample_desc, "swirl/command"), q,
                                 NULL);
  dds_delete_qos(q);
  if (announcer < 0 || admissions < 0 || sensing < 0 || a.commands < 0) return fail("an endpoint", -1);

  swirl_msg_Announcement hello;
  memset(&hello, 0, sizeof hello);
  hello.agent_id = a.id;
  hello.incarnation = a.incarnation;
  hello.radius = atof(argv[7]);
  hello.delta = atof(argv[8]);
  hello.sensing_range = hello.delta; /* the ring follows delta, as in a scenario without sensing_range */
  hello.start.x = atof(argv[3]);
  hello.start.y = atof(argv[4]);
  hello.goal = a.goal;
  hello.cooperative = true;

  int admitted = 0, code = -1;
  const double began = now_s();
  double next_announce = 0.0;
  while (code < 0) {
    if (now_s() - began > timeout) {
      fprintf(stderr, "cyclone_agent %d: timed out\n", a.id);
      code = 1;
      break;
    }
    if (!admitted && now_s() >= next_announce) {
      dds_write(announcer, &hello);
      next_announce = now_s() + 0.5;
    }
    void* samples[1] = {NULL};
    dds_sample_info_t info;
    while (code < 0 && dds_take(admissions, samples, &info, 1, 1) > 0) {
      const swirl_msg_Admission* m = samples[0];
      if (info.valid_data && m->incarnation == a.incarnation) {
        if (m->state == swirl_msg_REJECTED) {
          fprintf(stderr, "cyclone_agent %d: rejected by the world: %s\n", a.id, m->reason);
          code = 3;
        } else if (m->state == swirl_msg_ADMITTED && !admitted) {
          admitted = 1;
          printf("cyclone_agent %d: admitted\n", a.id);
        } else if (m->state == swirl_msg_RUN_FINISHED) {
          printf("cyclone_agent %d: the run finished: %s\n", a.id, m->reason);
          code = (!strcmp(m->reason, "arrived") || !strcmp(m->reason, "left")) ? 0 : 4;
        }
      }
      dds_return_loan(admissions, samples, 1);
    }
    while (code < 0 && dds_take(sensing, samples, &info, 1, 1) > 0) {
      const swirl_msg_SensingSample* s = samples[0];
      if (info.valid_data && s->agent_id == a.id) {
        admitted = 1; /* the world writes an agent's sensing only once it admitted it */
        if (leave_at >= 0.0 && s->time >= leave_at) {
          const swirl_msg_Vec3 zero = {0.0, 0.0, 0.0};
          for (int k = 0; k < 5; ++k) command(&a, 0, &zero, 1);
          printf("cyclone_agent %d: left at t = %.3f s\n", a.id, s->time);
          code = 0;
        } else {
          const swirl_msg_Vec3 u = attractor(&a, &s->position);
          command(&a, s->step, &u, 0);
        }
      }
      dds_return_loan(sensing, samples, 1);
    }
    dds_sleepfor(DDS_MSECS(1));
  }
  fflush(stdout);
  dds_sleepfor(DDS_MSECS(200)); /* let the last samples go out */
  dds_delete(participant);
  return code;
}
