/* A second vendor (docs/ros2.md): a Cyclone DDS C program, built from idl/ros2 with Debian's
 * idlc, that plays one ROS 2 robot in a Vantage run and watches the mission mirror, the way a
 * ROS 2 node with rmw_cyclonedds would. It subscribes <ns>/cmd_vel (geometry_msgs/Twist),
 * integrates the unicycle (x' = v cos phi, y' = v sin phi, phi' = omega) every `dt` seconds
 * with the latest command, and publishes <ns>/odom (nav_msgs/Odometry) and noise-free
 * bearings of the given targets within range and field of view on <ns>/bearings
 * (vantage_interfaces/BearingArray). It subscribes the mirror's /vantage/robots/<id>/pose and
 * /vantage/markers. Default partition, ROS 2's default QoS (reliable, volatile, keep last 10).
 * On SIGTERM/SIGINT it prints what it received and exits 0:
 *   commands <n> moving <n> last <v> <omega>
 *   mirror poses <n> last <x> <y> markers <n>
 *
 *   cyclone_ros2_robot <domain> <id> <x> <y> <phi> <dt> <range> <fov> <target:x:y>...
 * Run with CYCLONEDDS_URI naming a localhost-only configuration (deploy/README.md). */
#include <dds/dds.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "geometry_msgs.h"
#include "nav_msgs.h"
#include "vantage_interfaces.h"
#include "visualization_msgs.h"

static volatile sig_atomic_t stop_requested = 0;
static void on_signal(int sig) { (void)sig; stop_requested = 1; }

typedef struct {
  char id[64];
  double x, y;
} target_t;

static builtin_interfaces_msg_dds__Time_ now_stamp(void) {
  struct timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  builtin_interfaces_msg_dds__Time_ s = {(int32_t)t.tv_sec, (uint32_t)t.tv_nsec};
  return s;
}

static double wrap(double a) {
  while (a > M_PI) a -= 2.0 * M_PI;
  while (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

static dds_entity_t topic(dds_entity_t participant, const dds_topic_descriptor_t* type, const char* name) {
  dds_entity_t t = dds_create_topic(participant, type, name, NULL, NULL);
  if (t < 0) {
    fprintf(stderr, "cannot create topic %s: %s\n", name, dds_strretcode(-t));
    exit(1);
  }
  return t;
}

int main(int argc, char** argv) {
  if (argc < 9) {
    fprintf(stderr, "usage: cyclone_ros2_robot <domain> <id> <x> <y> <phi> <dt> <range> <fov> <target:x:y>...\n");
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const char* id = argv[2];
  double x = atof(argv[3]), y = atof(argv[4]), phi = atof(argv[5]);
  const double dt = atof(argv[6]), range = atof(argv[7]), fov = atof(argv[8]);
  const int n_targets = argc - 9;
  target_t* targets = calloc((size_t)(n_targets > 0 ? n_targets : 1), sizeof(target_t));
  for (int j = 0; j < n_targets; ++j)
    if (sscanf(argv[9 + j], "%63[^:]:%lf:%lf", targets[j].id, &targets[j].x, &targets[j].y) != 3) {
      fprintf(stderr, "bad target '%s' (id:x:y)\n", argv[9 + j]);
      return 2;
    }
  signal(SIGTERM, on_signal);
  signal(SIGINT, on_signal);

  dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "cannot create participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  /* ROS 2's default QoS: reliable, volatile, keep last 10. */
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);

  char name[256];
  snprintf(name, sizeof name, "rt/%s/odom", id);
  dds_entity_t odom = dds_create_writer(participant, topic(participant, &nav_msgs_msg_dds__Odometry__desc, name), qos, NULL);
  snprintf(name, sizeof name, "rt/%s/bearings", id);
  dds_entity_t bearings =
      dds_create_writer(participant, topic(participant, &vantage_interfaces_msg_dds__BearingArray__desc, name), qos, NULL);
  snprintf(name, sizeof name, "rt/%s/cmd_vel", id);
  dds_entity_t cmd = dds_create_reader(participant, topic(participant, &geometry_msgs_msg_dds__Twist__desc, name), qos, NULL);
  snprintf(name, sizeof name, "rt/vantage/robots/%s/pose", id);
  dds_entity_t mirror_pose =
      dds_create_reader(participant, topic(participant, &geometry_msgs_msg_dds__PoseStamped__desc, name), qos, NULL);
  dds_entity_t markers = dds_create_reader(
      participant, topic(participant, &visualization_msgs_msg_dds__MarkerArray__desc, "rt/vantage/markers"), qos, NULL);
  if (odom < 0 || bearings < 0 || cmd < 0 || mirror_pose < 0 || markers < 0) {
    fprintf(stderr, "cannot create the endpoints\n");
    return 1;
  }

  double speed = 0.0, omega = 0.0, mirror_x = NAN, mirror_y = NAN;
  long commands = 0, moving = 0, poses = 0, marker_arrays = 0;
  char frame[96];
  snprintf(frame, sizeof frame, "%s/base_link", id);
  vantage_interfaces_msg_dds__Bearing_* scan = calloc((size_t)(n_targets > 0 ? n_targets : 1), sizeof *scan);
  while (!stop_requested) {
    void* samples[1] = {NULL};
    dds_sample_info_t info[1];
    geometry_msgs_msg_dds__Twist_ twist;
    samples[0] = &twist;
    while (dds_take(cmd, samples, info, 1, 1) > 0)
      if (info[0].valid_data) {
        ++commands;
        speed = isfinite(twist.linear_.x_) ? twist.linear_.x_ : 0.0;
        omega = isfinite(twist.angular_.z_) ? twist.angular_.z_ : 0.0;
        if (speed != 0.0) ++moving;
      }
    /* Loaned samples for the mirror (sequences are allocated by the reader). */
    void* loaned[8] = {NULL};
    dds_sample_info_t infos[8];
    int n;
    while ((n = dds_take(mirror_pose, loaned, infos, 8, 8)) > 0) {
      for (int i = 0; i < n; ++i)
        if (infos[i].valid_data) {
          const geometry_msgs_msg_dds__PoseStamped_* p = loaned[i];
          ++poses;
          mirror_x = p->pose_.position_.x_;
          mirror_y = p->pose_.position_.y_;
        }
      dds_return_loan(mirror_pose, loaned, n);
    }
    while ((n = dds_take(markers, loaned, infos, 8, 8)) > 0) {
      for (int i = 0; i < n; ++i) marker_arrays += infos[i].valid_data ? 1 : 0;
      dds_return_loan(markers, loaned, n);
    }

    const builtin_interfaces_msg_dds__Time_ stamp = now_stamp();
    nav_msgs_msg_dds__Odometry_ o;
    memset(&o, 0, sizeof o);
    o.header_.stamp_ = stamp;
    o.header_.frame_id_ = "odom";
    o.child_frame_id_ = frame;
    o.pose_.pose_.position_.x_ = x;
    o.pose_.pose_.position_.y_ = y;
    o.pose_.pose_.orientation_.z_ = sin(phi / 2.0);
    o.pose_.pose_.orientation_.w_ = cos(phi / 2.0);
    o.twist_.twist_.linear_.x_ = speed;
    o.twist_.twist_.angular_.z_ = omega;
    dds_write(odom, &o);

    vantage_interfaces_msg_dds__BearingArray_ b;
    memset(&b, 0, sizeof b);
    b.header_.stamp_ = stamp;
    b.header_.frame_id_ = frame;
    uint32_t visible = 0;
    for (int j = 0; j < n_targets; ++j) {
      const double dx = targets[j].x - x, dy = targets[j].y - y, r = hypot(dx, dy);
      const double z = wrap(atan2(dy, dx) - phi);
      if (r <= 0.0 || r > range || fabs(z) > fov / 2.0) continue;
      scan[visible].target_id_ = targets[j].id;
      scan[visible].bearing_ = z;
      ++visible;
    }
    b.bearings_._length = b.bearings_._maximum = visible;
    b.bearings_._buffer = scan;
    b.bearings_._release = false;
    dds_write(bearings, &b);

    /* One substep of the unicycle with the latest command (docs/model.md §2). */
    x += speed * cos(phi) * dt;
    y += speed * sin(phi) * dt;
    phi = wrap(phi + omega * dt);
    dds_sleepfor(DDS_SECS(dt));
  }
  printf("commands %ld moving %ld last %.6f %.6f\n", commands, moving, speed, omega);
  printf("mirror poses %ld last %.9f %.9f markers %ld\n", poses, mirror_x, mirror_y, marker_arrays);
  fflush(stdout);
  dds_delete(participant);
  free(scan);
  free(targets);
  return 0;
}
